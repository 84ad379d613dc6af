# The paper's gallery, built on Debian 12 as README.md says, and compared
# with its baseline; the tests, as README.md runs them.
#
# Where the baseline lives:
#   - tests/baseline/paper.sha256.json, committed: the SHA-256 digests of what
#     `drillscope compare` compares in out/paper (each figure's pixels, each
#     CSV, summary.json's values without its timings), a few kilobytes.  It
#     alone decides pass or fail.
#   - the gallery artefact of the last successful gallery job on the default
#     branch, fetched through the jobs API with the job token: only to draw the
#     difference of a file whose digest changed.  When it has expired, the check
#     still runs; only the drawing is missing.
# How it is refreshed: when a change to the figures or numbers is intended,
#     ./build/drillscope compare out/paper --hashes tests/baseline/paper.sha256.json --write-hashes
# and commit the hash file with the change; every gallery job on the default
# branch leaves the image baseline of the jobs after it as its artefact.

stages: [test, gallery]

test:
  stage: test
  image: debian:12
  script:
    - apt-get update && apt-get install -y --no-install-recommends ca-certificates cmake make gcc libc6-dev pkg-config libosmesa6-dev libpng-dev clang clang-format libclang-rt-14-dev valgrind python3 python3-yaml chromium && bash tests/run_all.sh

gallery:
  stage: gallery
  image: debian:12
  needs: []
  script:
    - report_status=0
    - apt-get update && apt-get install -y --no-install-recommends ca-certificates cmake make gcc libc6-dev pkg-config libosmesa6-dev libpng-dev && cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build -j2 && ./build/drillscope report configs/paper.ini -o out/paper --strict || report_status=$?
    - apt-get install -y --no-install-recommends curl unzip
    - >
      curl --fail --location --silent --show-error --output baseline.zip
      --header "JOB-TOKEN: $CI_JOB_TOKEN"
      "$CI_API_V4_URL/projects/$CI_PROJECT_ID/jobs/artifacts/$CI_DEFAULT_BRANCH/download?job=gallery"
      && unzip -q baseline.zip -d baseline || echo "no image baseline: the hash file alone decides"
    - base=""; if [ -d baseline/out/paper ]; then base=baseline/out/paper; fi
    - ./build/drillscope compare $base out/paper --hashes tests/baseline/paper.sha256.json -o out/paper-diff
    - exit $report_status
  artifacts:
    when: always
    expire_in: 30 days
    paths:
      - out/paper
      - out/paper-diff
    exclude:
      - out/paper/parts/**/*
    reports:
      junit: out/paper-diff/junit.xml
