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
option(DS_TESTS "Build the tests (the presets turn them on)" OFF)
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

configure_file(cmake/ds_version.h.in ${PROJECT_BINARY_DIR}/include/drillscope/ds_version.h @ONLY)

add_subdirectory(src)

include(cmake/install.cmake)

# The tests are asked for (the presets in CMakePresets.json do): the
# program alone builds in half the time.
if(DS_TESTS OR DS_FUZZ)
  enable_testing()
  add_subdirectory(tests)
endif()
