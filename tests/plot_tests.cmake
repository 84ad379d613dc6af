# Plot engine: ticks, decimation, rendered layout; figures end to end.
ds_add_test(test_plot test_plot.c)
ds_add_test(test_figures test_figures.c)
