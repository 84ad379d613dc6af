#!/usr/bin/env bash
# The whole test suite, as CI runs it (README's test command calls this):
#   1. a strict build and every test (unit and end to end);
#   2. an AddressSanitizer + UndefinedBehaviorSanitizer build with clang, as
#      strict as the first (so both compilers' warnings are errors), and the
#      tests again (all but the install check, which links without the
#      sanitizer runtime);
#   3. the configuration parser under libFuzzer for 60 s (clang);
#   4. one end-to-end report under valgrind memcheck, no leaks allowed.
set -euo pipefail
cd "$(dirname "$0")/.."
src=$PWD
jobs=2
stage() { printf '\n==== %s\n' "$*"; }

stage "1/4 strict build, all tests"
cmake -S . -B build-test -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDS_WERROR=ON
cmake --build build-test -j$jobs
ctest --test-dir build-test --output-on-failure -j$jobs

stage "2/4 sanitizers (address, undefined) with clang, unit and end-to-end tests"
cmake -S . -B build-asan-clang -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=Debug -DDS_WERROR=ON \
  -DDS_SANITIZE=address,undefined
cmake --build build-asan-clang -j$jobs
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
LSAN_OPTIONS=suppressions=$src/tests/lsan.supp:print_suppressions=0 \
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest --test-dir build-asan-clang --output-on-failure -j$jobs -LE install

stage "3/4 fuzzing the configuration parser for 60 s"
cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDS_FUZZ=ON
cmake --build build-fuzz -j$jobs --target fuzz_config
rm -rf build-fuzz/corpus && mkdir -p build-fuzz/corpus
cp tests/configs_bad/*.ini configs/*.ini tests/configs/*.ini build-fuzz/corpus/
(cd build-fuzz && ./tests/fuzz_config -max_total_time=60 -timeout=10 -rss_limit_mb=2048 \
   -dict="$src/tests/fuzz_config.dict" -print_final_stats=1 corpus)

stage "4/4 an end-to-end report under valgrind memcheck"
rm -rf build-test/valgrind-report
valgrind --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect \
  --suppressions="$src/tests/valgrind.supp" \
  ./build-test/drillscope report tests/configs/report_tiny.ini -o build-test/valgrind-report --quiet

printf '\nchecks: 4 passed, 0 failed\n'
