# Render base: PNG writer/reader, OSMesa context + shaders, 2-D canvas.
ds_add_test(test_png test_png.c)
ds_add_test(test_gl test_gl.c)
ds_add_test(test_canvas test_canvas.c)
