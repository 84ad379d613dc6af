# What `cmake --install` puts where: the program, libdrillscope.a, the public
# headers only, the configurations, a CMake package (find_package(drillscope)
# gives drillscope::drillscope) and drillscope.pc.
include(CMakePackageConfigHelpers)
set(DS_PUBLIC_HEADERS drillscope.h ds_error.h ds_params.h ds_sim.h ds_record.h ds_batch.h
    ds_config.h ds_report.h)
list(TRANSFORM DS_PUBLIC_HEADERS PREPEND ${PROJECT_SOURCE_DIR}/include/drillscope/)
install(FILES ${DS_PUBLIC_HEADERS} ${PROJECT_BINARY_DIR}/include/drillscope/ds_version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/drillscope)
install(TARGETS drillscope EXPORT drillscope-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS drillscope_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(DS_CONFIGS paper.ini teaching.ini)
foreach(ini IN LISTS DS_CONFIGS)
  # the build tree's copy, so `./build/drillscope report paper` works before installing
  configure_file(configs/${ini} ${PROJECT_BINARY_DIR}/share/drillscope/${ini} COPYONLY)
  install(FILES configs/${ini} DESTINATION ${CMAKE_INSTALL_DATADIR}/drillscope)
endforeach()

set(DS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/drillscope)
install(EXPORT drillscope-targets NAMESPACE drillscope:: DESTINATION ${DS_CMAKE_DIR})
configure_package_config_file(cmake/drillscope-config.cmake.in
  ${PROJECT_BINARY_DIR}/drillscope-config.cmake INSTALL_DESTINATION ${DS_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/drillscope-config-version.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/drillscope-config.cmake
        ${PROJECT_BINARY_DIR}/drillscope-config-version.cmake DESTINATION ${DS_CMAKE_DIR})

# relocatable: the .pc finds the prefix from its own place (cmake --install --prefix ...)
file(RELATIVE_PATH DS_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
configure_file(cmake/drillscope.pc.in ${PROJECT_BINARY_DIR}/drillscope.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/drillscope.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
