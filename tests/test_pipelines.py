#!/usr/bin/env python3
"""The CI pipelines (.github/workflows/gallery.yml, .gitlab-ci.yml) parse as
YAML, run README.md's test command (<!-- ci:test -->) and its main command
(<!-- ci:main -->, the report with --strict) exactly as written there, on
Debian 12, compare the report with the committed hash file, upload the
gallery and the comparison, and publish junit.xml.

python3-yaml is required (CI installs it, as README's test command does):
without it the test fails, saying so, unless DS_ALLOW_NO_YAML=1, which makes
it skip (exit 77) for machines that cannot install it.

usage: test_pipelines.py SOURCE_DIR"""
import json
import os
import re
import sys

passed = failed = 0


def check(cond, what):
    global passed, failed
    if cond:
        passed += 1
    else:
        failed += 1
        print("check failed: " + what, file=sys.stderr)


def readme_block(text, tag):
    """The first ```sh block after <!-- TAG -->, as .ci/run reads ci:test."""
    lines, inside, started = [], False, False
    seen = False
    for line in text.splitlines():
        if not seen:
            seen = line.strip() == "<!-- %s -->" % tag
            continue
        if not started:
            started = line.startswith("```sh")
            continue
        if line.startswith("```"):
            break
        lines.append(line)
    return "\n".join(lines).strip()


def main():
    src = sys.argv[1]
    try:
        import yaml
    except ImportError:
        if os.environ.get("DS_ALLOW_NO_YAML") == "1":
            print("test_pipelines: SKIPPED: python3-yaml is not installed (DS_ALLOW_NO_YAML=1)")
            return 77
        print("test_pipelines: python3-yaml is not installed: apt-get install python3-yaml "
              "(CI installs it; DS_ALLOW_NO_YAML=1 skips this test)", file=sys.stderr)
        return 1
    readme = open(os.path.join(src, "README.md"), encoding="utf-8").read()
    main_cmd, test_cmd = readme_block(readme, "ci:main"), readme_block(readme, "ci:test")
    check(main_cmd.endswith("./build/drillscope report configs/paper.ini -o out/paper"),
          "README's main command ends with the report: " + main_cmd)
    check("python3-yaml" in test_cmd, "README's test command installs python3-yaml")
    strict = main_cmd + " --strict"
    compare = ("./build/drillscope compare $base out/paper --hashes "
               "tests/baseline/paper.sha256.json -o out/paper-diff")

    # GitHub Actions
    gh = yaml.safe_load(open(os.path.join(src, ".github/workflows/gallery.yml"), encoding="utf-8"))
    check(isinstance(gh, dict) and "jobs" in gh, "gallery.yml has jobs")
    jobs = gh.get("jobs", {})
    for name in ("test", "gallery"):
        check(jobs.get(name, {}).get("container") == "debian:12",
              "gallery.yml: job %s runs in debian:12" % name)
    runs = {n: [s.get("run", "") for s in j.get("steps", [])] for n, j in jobs.items()}
    uses = {n: [s for s in j.get("steps", []) if "uses" in s] for n, j in jobs.items()}
    check(test_cmd in runs.get("test", []), "gallery.yml: the test job runs README's ci:test")
    check(strict in runs.get("gallery", []),
          "gallery.yml: the gallery job runs README's ci:main with --strict")
    check(any(compare in r for r in runs.get("gallery", [])), "gallery.yml: compares")
    uploads = [s.get("with", {}).get("path", "") for s in uses.get("gallery", [])
               if s["uses"].startswith("actions/upload-artifact@")]
    check(any("out/paper\n" in p or p == "out/paper" for p in uploads) and
          any("out/paper-diff" in p for p in uploads), "gallery.yml uploads the gallery and diff")
    check(any(s.get("with", {}).get("report_paths") == "out/paper-diff/junit.xml"
              for s in uses.get("gallery", [])), "gallery.yml publishes junit.xml")
    check(all(s.get("uses", "").startswith("actions/checkout@") for s in
              jobs.get("gallery", {}).get("steps", [])[:1]), "gallery.yml checks out first")

    # GitLab CI
    gl = yaml.safe_load(open(os.path.join(src, ".gitlab-ci.yml"), encoding="utf-8"))
    for name in ("test", "gallery"):
        check(gl.get(name, {}).get("image") == "debian:12",
              ".gitlab-ci.yml: job %s runs in debian:12" % name)
    check(gl.get("test", {}).get("script") == [test_cmd],
          ".gitlab-ci.yml: the test job runs README's ci:test")
    script = gl.get("gallery", {}).get("script", [])
    check(any(line.startswith(strict + " ") or line == strict for line in script),
          ".gitlab-ci.yml: the gallery job runs README's ci:main with --strict")
    check(compare in script, ".gitlab-ci.yml: compares")
    art = gl.get("gallery", {}).get("artifacts", {})
    check("out/paper" in art.get("paths", []) and "out/paper-diff" in art.get("paths", []),
          ".gitlab-ci.yml keeps the gallery and diff")
    check(art.get("reports", {}).get("junit") == "out/paper-diff/junit.xml" and
          art.get("when") == "always", ".gitlab-ci.yml publishes junit.xml, also on failure")

    # both say where the baseline lives; the hash file is there and well formed
    for path in (".github/workflows/gallery.yml", ".gitlab-ci.yml"):
        head = open(os.path.join(src, path), encoding="utf-8").read().split("\n\n")[0]
        check("Where the baseline lives" in head and "How it is refreshed" in head,
              path + ": the comment at the top says where the baseline lives")
    hashes = json.load(open(os.path.join(src, "tests/baseline/paper.sha256.json")))
    check(isinstance(hashes, dict) and len(hashes) >= 10 and
          all(re.fullmatch("[0-9a-f]{64}", v) for v in hashes.values()) and
          "summary.json" in hashes and "fig05.png" in hashes,
          "tests/baseline/paper.sha256.json holds the report's digests")
    print("%d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
