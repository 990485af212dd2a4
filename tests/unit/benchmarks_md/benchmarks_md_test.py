#!/usr/bin/env python3
"""tools/scripts/benchmarks_md.py on fixture entries, so docs/benchmarks.md cannot rot silently.

Usage: benchmarks_md_test.py SCRIPT FIXTURE_DIR. Checks that `render` turns the fixture entries of
`bench plan`, `bench mbm` and `bench grasp` (fixtures/*.json, in the commands' --json shapes) into
exactly fixtures/expected.md, whatever their order on the command line; that `render` refuses an
entry without a command or commit with exit 2 naming the file and the field; and that `record`
stores a command's JSON with its command line, commit and exit code.
"""
import json
import os
import subprocess
import sys
import tempfile

SCRIPT, FIXTURES = sys.argv[1], sys.argv[2]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL: " + what)


def run(*args, **kw):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True, **kw)


entries = [os.path.join(FIXTURES, n) for n in ("grasp.json", "plan.json", "mbm.json")]
with open(os.path.join(FIXTURES, "expected.md"), encoding="utf-8") as f:
    expected = f.read()
for order in (entries, list(reversed(entries))):
    r = run("render", *order)
    check(r.returncode == 0, f"render exits 0 (got {r.returncode}: {r.stderr.strip()})")
    check(r.stdout == expected, "render output equals fixtures/expected.md")
    if r.stdout != expected:
        import difflib
        sys.stdout.writelines(difflib.unified_diff(expected.splitlines(True),
                                                   r.stdout.splitlines(True), "expected", "got"))

with tempfile.TemporaryDirectory() as tmp:
    # Every entry names its command and commit in the page.
    out = os.path.join(tmp, "benchmarks.md")
    r = run("render", *entries, "--output", out)
    check(r.returncode == 0 and open(out, encoding="utf-8").read() == expected,
          "render --output writes the same page")
    for path in entries:
        with open(path, encoding="utf-8") as f:
            e = json.load(f)
        check(e["command"] in expected and e["commit"] in expected,
              f"the page names the command and the commit of {os.path.basename(path)}")

    # A broken entry: exit 2, the file and the field named.
    with open(entries[1], encoding="utf-8") as f:
        broken = json.load(f)
    del broken["commit"]
    bad = os.path.join(tmp, "broken.json")
    with open(bad, "w", encoding="utf-8") as f:
        json.dump(broken, f)
    r = run("render", bad)
    check(r.returncode == 2 and "broken.json" in r.stderr and "'commit'" in r.stderr,
          f"a missing field is exit 2 naming file and field (got {r.returncode}: {r.stderr})")

    # record: a stand-in `ambidex` that prints progress then one JSON line and exits 1.
    fake = os.path.join(tmp, "ambidex")
    with open(fake, "w", encoding="utf-8") as f:
        f.write("#!/bin/sh\necho 'progress' >&2\necho '{\"runs\": 2, \"success_rate\": 0.5}'\n"
                "exit 1\n")
    os.chmod(fake, 0o755)
    entry = os.path.join(tmp, "plan.json")
    r = run("record", entry, "--commit", "abc123", "--", fake, "bench", "plan", "s.yaml",
            "--runs", "2", "--json")
    check(r.returncode == 0, f"record exits 0 (got {r.returncode}: {r.stderr})")
    with open(entry, encoding="utf-8") as f:
        e = json.load(f)
    check(e["bench"] == "plan" and e["commit"] == "abc123" and e["exit_code"] == 1 and
          e["command"] == "ambidex bench plan s.yaml --runs 2 --json" and
          e["result"] == {"runs": 2, "success_rate": 0.5},
          f"record stores bench, command, commit, exit code and result (got {e})")
    r = run("record", entry, "--", fake, "bench", "plan", "s.yaml")
    check(r.returncode == 2, "record refuses a command without --json")

print("benchmarks_md_test: " + ("OK" if not failures else f"{len(failures)} failed"))
sys.exit(1 if failures else 0)
