cmake_minimum_required(VERSION 3.25)
project(drillscope VERSION 0.1.0 LANGUAGES C
        DESCRIPTION "Headless visual report generator for drillstring dynamics with an antistall tool")

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DS_WERROR "Treat warnings as errors" OFF)
set(DS_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
option(DS_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
# zlib comes with libpng; the own PNG encoder calls its adler32 directly
pkg_check_modules(ZLIB REQUIRED IMPORTED_TARGET zlib)
find_package(Threads REQUIRED)

set(DS_WARNINGS -Wall -Wextra -Wshadow -Wconversion -Wdouble-promotion
    -Wmissing-prototypes -Wstrict-prototypes -Wvla -Wformat=2)
if(DS_WERROR)
  list(APPEND DS_WARNINGS -Werror)
endif()
if(DS_SANITIZE)
  add_compile_options(-fsanitize=${DS_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${DS_SANITIZE})
endif()

# Shaders are embedded at build time so the program works from any directory;
# DRILLSCOPE_SHADER_DIR overrides them at run time for development.
file(GLOB DS_SHADER_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.vert
     ${PROJECT_SOURCE_DIR}/shaders/*.frag)
set(DS_SHADER_C ${PROJECT_BINARY_DIR}/generated/ds_shaders_embedded.c)
add_custom_command(
  OUTPUT ${DS_SHADER_C}
  COMMAND ${CMAKE_COMMAND} -DOUT=${DS_SHADER_C} -DSHADER_DIR=${PROJECT_SOURCE_DIR}/shaders
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${DS_SHADER_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding shaders")

include(src/core/sources.cmake)
include(src/io/sources.cmake)
include(src/render/sources.cmake)

add_library(drillscope ${DS_CORE_SOURCES} ${DS_IO_SOURCES} ${DS_RENDER_SOURCES} ${DS_SHADER_C})
target_include_directories(drillscope
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/src/render)
target_compile_options(drillscope PRIVATE ${DS_WARNINGS})
target_compile_definitions(drillscope PRIVATE DS_VERSION="${PROJECT_VERSION}"
                           DS_SOURCE_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders")
target_link_libraries(drillscope PUBLIC PkgConfig::OSMESA PkgConfig::PNG PkgConfig::ZLIB Threads::Threads m)
set_target_properties(drillscope PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)

include(src/cli/sources.cmake)
add_executable(drillscope_cli ${DS_CLI_SOURCES})
set_target_properties(drillscope_cli PROPERTIES OUTPUT_NAME drillscope)
target_include_directories(drillscope_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(drillscope_cli PRIVATE ${DS_WARNINGS})
target_compile_definitions(drillscope_cli PRIVATE DS_VERSION="${PROJECT_VERSION}")
target_link_libraries(drillscope_cli PRIVATE drillscope)

install(TARGETS drillscope drillscope_cli
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/drillscope DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES configs/paper.ini DESTINATION ${CMAKE_INSTALL_DATADIR}/drillscope OPTIONAL)
# relocatable: the .pc finds the prefix from its own place (cmake --install --prefix ...)
file(RELATIVE_PATH DS_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
configure_file(cmake/drillscope.pc.in ${PROJECT_BINARY_DIR}/drillscope.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/drillscope.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

enable_testing()
add_subdirectory(tests)
