# Plot engine: ticks, decimation, rendered layout; figures end to end.
ds_add_test(test_plot test_plot.c)
ds_add_test(test_figures test_figures.c)
# Colormaps, contour lines, heatmaps (with the demo figure heatmap_demo.png).
ds_add_test(test_colormap test_colormap.c)
ds_add_test(test_contour test_contour.c)
ds_add_test(test_heatmap test_heatmap.c)
