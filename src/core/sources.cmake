# Sources of src/core (simulation core), listed explicitly.
set(DS_CORE_SOURCES
  src/core/error.c
  src/core/params.c
)
