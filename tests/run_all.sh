#!/usr/bin/env bash
# The whole test suite, as CI runs it (README's test command calls this).
# Each stage is a CMake preset (CMakePresets.json), so any one of them runs
# alone as `cmake --preset P && cmake --build --preset P && ctest --preset P`:
#   1. strict   a gcc build with warnings as errors, every test (unit, end to
#               end, install, layering, formatting);
#   2. asan     clang with AddressSanitizer + UndefinedBehaviorSanitizer, as
#               strict, the tests again (all but the install check, which
#               links without the sanitizer runtime);
#   3. fuzz     the configuration parser under libFuzzer for 60 s;
#   4. valgrind one end-to-end report under valgrind memcheck (the strict
#               build), no leaks allowed;
#   5. tsan     clang with ThreadSanitizer, the tests of the drawing that
#               splits its rows over threads (canvas, plots, heatmaps).
set -euo pipefail
cd "$(dirname "$0")/.."
stage() { printf '\n==== %s\n' "$*"; }

stage "1/5 strict build, all tests"
cmake --preset strict
cmake --build --preset strict
ctest --preset strict
stage "2/5 sanitizers (address, undefined) with clang"
cmake --preset asan
cmake --build --preset asan
ctest --preset asan
stage "3/5 fuzzing the configuration parser for 60 s"
cmake --preset fuzz
cmake --build --preset fuzz
ctest --preset fuzz
stage "4/5 an end-to-end report under valgrind memcheck"
ctest --preset valgrind
stage "5/5 thread sanitizer on the drawing's threads with clang"
cmake --preset tsan
cmake --build --preset tsan
ctest --preset tsan

printf '\nchecks: 5 passed, 0 failed\n'
