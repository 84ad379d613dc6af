# Stroke font: unit tests, plus a preview program (not a test) that writes
# PNGs of the glyph table and sample labels to /tmp/font_preview.
ds_add_test(test_font test_font.c)

add_executable(font_preview font_preview.c)
target_include_directories(font_preview PRIVATE ${DS_LAYER_INCLUDE_DIRS})
target_compile_options(font_preview PRIVATE ${DS_WARNINGS})
target_link_libraries(font_preview PRIVATE drillscope m)
