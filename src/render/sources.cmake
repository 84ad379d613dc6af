# Sources of src/render (GL backend, shaders, canvas, font, plots, scenes), listed explicitly.
set(DS_RENDER_SOURCES
)
