# render: drawing only (GL backend and shaders for the 3-D view; the 2-D
# canvas on the CPU; font, plots, scenes,
# frames): no files written, no configuration read.
# Shaders are embedded at build time so the program works from any directory;
# DRILLSCOPE_SHADER_DIR overrides them at run time for development.
file(GLOB DS_SHADER_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.vert
     ${PROJECT_SOURCE_DIR}/shaders/*.frag)
set(DS_SHADER_C ${PROJECT_BINARY_DIR}/generated/ds_shaders_embedded.c)
add_custom_command(
  OUTPUT ${DS_SHADER_C}
  COMMAND ${CMAKE_COMMAND} -DOUT=${DS_SHADER_C} -DSHADER_DIR=${PROJECT_SOURCE_DIR}/shaders
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${DS_SHADER_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding shaders")
ds_layer(render DEPENDS base core
  SOURCES font.c gl_backend.c shader.c polyline.c glyph_atlas.c raster.c canvas.c scene.c
          profile_view.c frame.c
          plot.c esdiagram.c colormap.c contour.c ${DS_SHADER_C}
  PRIVATE_LIBS PkgConfig::OSMESA)
