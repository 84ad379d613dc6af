# Sources of src/core (simulation core), listed explicitly.
set(DS_CORE_SOURCES
  src/core/error.c
  src/core/clock.c
  src/core/params.c
  src/core/linalg.c
  src/core/model.c
  src/core/history.c
  src/core/sim.c
  src/core/record.c
  src/core/batch.c
  src/core/stability.c
)

# The integrator's step is compiled for baseline x86-64 and for AVX2, and the
# two must round identically: never contract a * b + c into a fused
# multiply-add (ISO C mode already implies this; say it so that no
# toolchain default changes it).
set_source_files_properties(src/core/sim.c PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
