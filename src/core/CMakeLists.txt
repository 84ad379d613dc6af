# core: the simulation (parameters, models, history, integrator, records, batches).
ds_layer(core DEPENDS base
  SOURCES params.c linalg.c model.c history.c sim.c record.c batch.c batch_means.c stability.c
  PRIVATE_LIBS Threads::Threads)
# The integrator's step is compiled for baseline x86-64 and for AVX2, and the
# two must round identically: never contract a * b + c into a fused
# multiply-add (ISO C mode already implies this; say it so that no
# toolchain default changes it).
set_source_files_properties(sim.c PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
