# The paper's gallery, built on Debian 12 as README.md says, and compared
# with its baseline; the tests, as README.md runs them.
#
# Where the baseline lives:
#   - tests/baseline/paper.sha256.json, committed: the SHA-256 digests of what
#     `drillscope compare` compares in out/paper (each figure's pixels, each
#     CSV, summary.json's values without its timings), a few kilobytes.  It
#     alone decides pass or fail.
#   - the images of the last successful run on main, kept in the Actions cache
#     (key gallery-baseline-<commit>; a pull request restores the newest one):
#     only to draw the difference of a file whose digest changed.  When the
#     cache has been evicted, the check still runs; only the drawing is missing.
# How it is refreshed: when a change to the figures or numbers is intended,
#     ./build/drillscope compare out/paper --hashes tests/baseline/paper.sha256.json --write-hashes
# and commit the hash file with the change; every successful run on main saves
# its out/paper as the image baseline of the runs after it.
name: gallery

on:
  push:
    branches: [main]
  pull_request:

permissions:
  contents: read
  checks: write # the JUnit report

defaults:
  run:
    shell: bash

jobs:
  test:
    runs-on: ubuntu-latest
    container: debian:12
    steps:
      - uses: actions/checkout@v4
      - name: Tests (README.md, ci:test)
        run: apt-get update && apt-get install -y --no-install-recommends ca-certificates cmake make gcc libc6-dev pkg-config libosmesa6-dev libpng-dev clang clang-format libclang-rt-14-dev valgrind python3 python3-yaml chromium && bash tests/run_all.sh

  gallery:
    runs-on: ubuntu-latest
    container: debian:12
    steps:
      - uses: actions/checkout@v4
      - name: Build and report (README.md, ci:main, with --strict)
        id: report
        continue-on-error: true
        run: apt-get update && apt-get install -y --no-install-recommends ca-certificates cmake make gcc libc6-dev pkg-config libosmesa6-dev libpng-dev && cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build -j2 && ./build/drillscope report configs/paper.ini -o out/paper --strict
      - name: Restore the image baseline (the last run on main)
        uses: actions/cache/restore@v4
        with:
          path: baseline/paper
          key: gallery-baseline-${{ github.sha }}
          restore-keys: gallery-baseline-
      - name: Compare with the baseline
        id: compare
        run: |
          base=""
          if [ -d baseline/paper ]; then base=baseline/paper; fi
          ./build/drillscope compare $base out/paper --hashes tests/baseline/paper.sha256.json -o out/paper-diff
      - name: Upload the gallery
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: gallery
          path: |
            out/paper
            !out/paper/parts
      - name: Upload the comparison
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: gallery-diff
          path: out/paper-diff
          if-no-files-found: ignore
      - name: Publish junit.xml
        if: always()
        uses: mikepenz/action-junit-report@v4
        with:
          report_paths: out/paper-diff/junit.xml
          check_name: gallery comparison
          detailed_summary: true
      - name: Keep this run's images as the next baseline (main only)
        if: github.ref == 'refs/heads/main' && steps.report.outcome == 'success' && steps.compare.outcome == 'success'
        run: ./build/drillscope compare baseline/paper out/paper --update
      - name: Save the image baseline (main only)
        if: github.ref == 'refs/heads/main' && steps.report.outcome == 'success' && steps.compare.outcome == 'success'
        uses: actions/cache/save@v4
        with:
          path: baseline/paper
          key: gallery-baseline-${{ github.sha }}
      - name: Fail when the report failed
        if: steps.report.outcome == 'failure'
        run: exit 1
