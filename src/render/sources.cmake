# Sources of src/render (GL backend, shaders, canvas, font, plots, scenes), listed explicitly.
set(DS_RENDER_SOURCES
  src/render/font.c
  src/render/gl_backend.c
  src/render/shader.c
  src/render/polyline.c
  src/render/canvas.c
  src/render/render_bench.c
  src/render/scene.c
  src/render/profile_view.c
  src/render/frame.c
  src/render/animate.c
  src/render/plot.c
  src/render/plot_bench.c
  src/render/esdiagram.c
  src/render/figures.c
)
