# Animation: the 3-D scene, the composite frame pipeline.
ds_add_test(test_scene test_scene.c)
ds_add_test(test_animate test_animate.c)
ds_add_test(test_frames test_frames.c)
