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
)
