# bench: the figures `drillscope bench` prints; linked into the program only.
ds_layer(bench DEPENDS report SOURCES bench_sim.c bench_map.c bench_stability.c bench_render.c bench_plot.c bench_animation.c)
