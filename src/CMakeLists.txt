# One folder per layer, each an object library that links only the layers
# below it.  A layer's own directory is on the include path of the layers
# that link it and of nobody else, so an include that points up does not
# compile; tests/check_layers.cmake also checks every #include against the
# graph below and that it has no cycle.
#
#   base <- core <- config            base <- image
#   render <- {base, core}            report <- {base, core, config, image, render}
#   bench <- report (and below)       cli <- bench, report (and below)
#
# The library (libdrillscope.a) is base..report; bench and cli make the program.

# ds_layer(NAME DEPENDS lower layers... SOURCES files... [PRIVATE_LIBS imported targets...])
function(ds_layer name)
  cmake_parse_arguments(L "" "" "DEPENDS;SOURCES;PRIVATE_LIBS" ${ARGN})
  add_library(ds_${name} OBJECT ${L_SOURCES})
  target_include_directories(ds_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                             ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include)
  foreach(dep ${L_DEPENDS})
    target_link_libraries(ds_${name} PUBLIC ds_${dep})
  endforeach()
  if(L_PRIVATE_LIBS)
    target_link_libraries(ds_${name} PRIVATE ${L_PRIVATE_LIBS})
  endif()
  target_compile_options(ds_${name} PRIVATE ${DS_WARNINGS})
endfunction()

set(DS_LIBRARY_LAYERS base core config image render report)
foreach(layer ${DS_LIBRARY_LAYERS} bench cli)
  add_subdirectory(${layer})
endforeach()
# every layer's directory, for white-box tests
set(DS_LAYER_INCLUDE_DIRS "" PARENT_SCOPE)
foreach(layer ${DS_LIBRARY_LAYERS} bench cli)
  list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/${layer})
endforeach()
set(DS_LAYER_INCLUDE_DIRS ${dirs} PARENT_SCOPE)

add_library(drillscope STATIC)
add_library(drillscope::drillscope ALIAS drillscope)
foreach(layer ${DS_LIBRARY_LAYERS})
  target_sources(drillscope PRIVATE $<TARGET_OBJECTS:ds_${layer}>)
endforeach()
target_include_directories(drillscope PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# no public header needs OSMesa or libpng: they are the static library's
# link dependencies only
target_link_libraries(drillscope PRIVATE PkgConfig::OSMESA PkgConfig::PNG PkgConfig::ZLIB
                      Threads::Threads m)
set_target_properties(drillscope PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0
                      EXPORT_NAME drillscope)

add_executable(drillscope_cli $<TARGET_OBJECTS:ds_cli> $<TARGET_OBJECTS:ds_bench>)
set_target_properties(drillscope_cli PROPERTIES OUTPUT_NAME drillscope
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(drillscope_cli PRIVATE drillscope)
