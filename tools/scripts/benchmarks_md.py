#!/usr/bin/env python3
"""docs/benchmarks.md from the `--json` outputs of `ambidex bench plan|mbm|grasp`.

Two subcommands, Python 3 standard library only:

  record OUT.json -- ambidex bench plan scenes/kitchen.yaml --runs 200 --json ...
      runs the command, checks that its stdout is one JSON object, and writes OUT.json:
      {"bench": "plan"|"mbm"|"grasp", "command": "...", "commit": "...", "dirty": bool,
       "dirty_files": [paths with uncommitted changes], "date": "YYYY-MM-DD", "exit_code": N,
       "result": {the command's JSON}}.
      The command's exit code is recorded, not judged (bench exits 1 when a run failed).

  render ENTRY.json... [--output FILE]
      writes the Markdown page (stdout by default), one section per entry, each with its
      command and its commit.

The page is regenerated, never edited by hand: record the entries again, then render them.
"""

import argparse
import datetime
import json
import os
import subprocess
import sys

STAT_KEYS = ("median", "mean", "p95", "max")


def fail(message):
    print(f"benchmarks_md: {message}", file=sys.stderr)
    sys.exit(2)


def bench_kind(argv):
    """'plan', 'mbm' or 'grasp' from a command line `... bench KIND ...`."""
    for i, word in enumerate(argv[:-1]):
        if word == "bench" and argv[i + 1] in ("plan", "mbm", "grasp"):
            return argv[i + 1]
    fail("the command is not `ambidex bench plan|mbm|grasp ...`: " + " ".join(argv))


def git(*args):
    try:
        return subprocess.run(["git", *args], capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return ""


def shown_command(argv):
    """The command as a reader would type it from the repository root."""
    words = list(argv)
    if words and os.path.basename(words[0]) == "ambidex":
        words[0] = "ambidex"
    return " ".join(words)


def record(args):
    argv = args.command
    if not argv:
        fail("record: no command after --")
    kind = bench_kind(argv)
    if "--json" not in argv:
        fail("record: the command must print JSON (--json)")
    try:
        proc = subprocess.run(argv, stdout=subprocess.PIPE, text=True)
    except OSError as e:
        fail(f"record: cannot run {argv[0]}: {e}")
    lines = [line for line in proc.stdout.splitlines() if line.strip()]
    if not lines:
        fail(f"record: no output (exit {proc.returncode})")
    try:
        result = json.loads(lines[-1])
    except json.JSONDecodeError as e:
        fail(f"record: the last stdout line is not JSON ({e})")
    commit = args.commit or git("rev-parse", "HEAD").strip() or "unknown"
    # Uncommitted changes when the command ran (the build may hold them): tracked and untracked.
    # The entries themselves (docs/benchmarks/, docs/benchmarks.md) change while a set is being
    # recorded one after another and hold no code: they do not count.
    root = git("rev-parse", "--show-toplevel").strip() or os.getcwd()
    entries = os.path.relpath(os.path.dirname(os.path.abspath(args.output)), root) + "/"
    changed = [line[3:] for line in git("status", "--porcelain").splitlines() if line]
    dirty_files = sorted(
        p for p in changed if not (p.startswith(entries) or p == "docs/benchmarks.md")
    )
    entry = {
        "bench": kind,
        "command": shown_command(argv),
        "commit": commit,
        "dirty": bool(dirty_files),
        "dirty_files": dirty_files,
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d"),
        "exit_code": proc.returncode,
        "result": result,
    }
    if kind == "grasp" and not args.keep_runs:
        entry["result"].pop("runs", None)  # per-run summaries: in the report folder
    with open(args.output, "w", encoding="utf-8") as f:
        json.dump(entry, f, indent=1, sort_keys=True)
        f.write("\n")
    return 0


def num(value, digits=3):
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return f"{value:.{digits}f}"
    return str(value)


def stat_row(label, stats, unit, digits=3):
    if not isinstance(stats, dict):
        return None
    cells = [num(stats.get(k), digits) for k in STAT_KEYS]
    return f"| {label} | " + " | ".join(cells) + f" | {unit} |"


def stat_table(rows):
    out = ["| figure | median | mean | p95 | max | unit |", "|---|---:|---:|---:|---:|---|"]
    out += [r for r in rows if r]
    return out


def plan_tables(r):
    out = [
        f"Runs {num(r.get('runs'))}, success rate {num(r.get('success_rate'))}, "
        f"IK solutions (mean) {num(r.get('ik_solutions_mean'), 2)}.",
        "",
    ]
    out += stat_table([
        stat_row("planning", r.get("planning_ms"), "ms"),
        stat_row("smoothing", r.get("smoothing_ms"), "ms"),
        stat_row("total", r.get("total_ms"), "ms"),
        stat_row("raw path length", r.get("raw_path_length"), "rad"),
        stat_row("path length", r.get("path_length"), "rad"),
    ])
    peer = r.get("peer")
    if isinstance(peer, dict):
        out += ["", f"Peer `{peer.get('name', '?')}`, success rate "
                    f"{num(peer.get('success_rate'))} (its total includes its IK goal set):", ""]
        out += stat_table([
            stat_row("IK goal set", peer.get("ik_ms"), "ms"),
            stat_row("planning", peer.get("planning_ms"), "ms"),
            stat_row("smoothing", peer.get("smoothing_ms"), "ms"),
            stat_row("total", peer.get("total_ms"), "ms"),
            stat_row("total without IK", peer.get("total_without_ik_ms"), "ms"),
            stat_row("path length", peer.get("path_length"), "rad"),
        ])
        ratios = [(k, r[k]) for k in sorted(r) if k.startswith("speedup_")]
        if ratios:
            out += ["", "Peer / Ambidex: " +
                    ", ".join(f"{k[len('speedup_'):]} {num(v, 2)}x" for k, v in ratios) + "."]
    return out


def mbm_tables(r):
    out = [f"Problems {num(r.get('problems'))}, valid {num(r.get('valid'))}, "
           f"solved {num(r.get('solved'))}.", ""]
    pooled = r.get("pooled", {})
    out += stat_table([
        stat_row("planning", pooled.get("planning_ms"), "ms", 4),
        stat_row("simplify", pooled.get("simplify_ms"), "ms", 4),
        stat_row("total", pooled.get("total_ms"), "ms", 4),
        stat_row("raw path length", pooled.get("raw_path_length"), "rad"),
        stat_row("path length", pooled.get("path_length"), "rad"),
    ])
    scenes = r.get("scenes", {})
    if scenes:
        out += ["", "Per scene (medians):", "",
                "| scene | solved | planning ms | simplify ms | total ms | length rad |",
                "|---|---:|---:|---:|---:|---:|"]
        for name in sorted(scenes):
            s = scenes[name]
            med = lambda key, d=4: num(s.get(key, {}).get("median"), d)
            out.append(f"| {name} | {num(s.get('solved'))} | "
                       f"{med('planning_ms')} | {med('simplify_ms')} | {med('total_ms')} | "
                       f"{med('path_length', 3)} |")
    peer = r.get("peer")
    if isinstance(peer, dict):
        pp = peer.get("pooled", {})
        out += ["", f"Peer `{peer.get('name', '?')}`, solved {num(peer.get('solved'))}:", ""]
        out += stat_table([
            stat_row("planning", pp.get("planning_ms"), "ms", 4),
            stat_row("simplify", pp.get("simplify_ms"), "ms", 4),
            stat_row("total", pp.get("total_ms"), "ms", 4),
            stat_row("path length", pp.get("path_length"), "rad"),
        ])
        if "speedup_total_median" in r:
            out += ["", f"Peer / Ambidex, total median: {num(r['speedup_total_median'], 2)}x."]
    return out


def grasp_tables(r):
    fams = r.get("families", {})
    rows = [(name, fams[name]) for name in sorted(fams)]
    if isinstance(r.get("pooled"), dict):
        rows.append(("pooled (families that promise a lift)", r["pooled"]))
    out = ["| family | runs | as promised | rate | lifted | error mm median / p95 / max | "
           "shift mm median / max | plan ms median / p95 |",
           "|---|---:|---:|---:|---:|---|---|---|"]
    for name, f in rows:
        e, s, p = (f.get(k) or {} for k in ("error_mm", "shift_mm", "plan_ms"))  # null: no lift
        out.append(
            f"| {name} | {num(f.get('runs'))} | {num(f.get('as_promised'))} | "
            f"{num(f.get('rate'))} | {num(f.get('lifted'))} | "
            f"{num(e.get('median'), 2)} / {num(e.get('p95'), 2)} / {num(e.get('max'), 2)} | "
            f"{num(s.get('median'), 2)} / {num(s.get('max'), 2)} | "
            f"{num(p.get('median'), 2)} / {num(p.get('p95'), 2)} |")
    classes = {}
    for _, f in rows[:len(fams)]:
        for c, n in (f.get("classes") or {}).items():
            classes[c] = classes.get(c, 0) + n
    if classes:
        out += ["", "Classes of the runs that did not lift, over all families: " +
                ", ".join(f"{c} {classes[c]}" for c in sorted(classes)) + "."]
    failures = r.get("failures", [])
    out += ["", f"Runs not as promised: {len(failures)}."]
    for f in failures:
        out.append(f"- {f.get('family', '?')} scene {f.get('scene_seed', '?')} seed "
                   f"{f.get('seed', '?')}: {f.get('class', '?')}; rerun: `{f.get('rerun', '')}`")
    return out


TITLES = {
    "plan": "`ambidex bench plan`: the paper's Table I on a kitchen scene",
    "mbm": "`ambidex bench mbm`: the MotionBenchMaker Panda problems",
    "grasp": "`ambidex bench grasp`: the grasp demo over generated kitchens",
}
RENDER = {"plan": plan_tables, "mbm": mbm_tables, "grasp": grasp_tables}
ORDER = {"plan": 0, "mbm": 1, "grasp": 2}


def render(args):
    entries = []
    for path in args.entries:
        try:
            with open(path, encoding="utf-8") as f:
                e = json.load(f)
        except (OSError, json.JSONDecodeError) as err:
            fail(f"{path}: {err}")
        for key in ("bench", "command", "commit", "result"):
            if key not in e:
                fail(f"{path}: field '{key}' missing")
        if e["bench"] not in RENDER:
            fail(f"{path}: field 'bench': unknown benchmark '{e['bench']}'")
        entries.append(e)
    entries.sort(key=lambda e: (ORDER[e["bench"]], e["command"]))
    out = [
        "# Benchmark figures",
        "",
        "Generated by `tools/scripts/benchmarks_md.py` from the `--json` output of each command",
        "below; do not edit by hand. To refresh: `python3 tools/scripts/benchmarks_md.py record",
        "ENTRY.json -- <command>` for each entry (from the repository root, with the build's",
        "`ambidex`), then `python3 tools/scripts/benchmarks_md.py render docs/benchmarks/*.json",
        "--output docs/benchmarks.md`. Times are wall-clock on the machine that ran them and",
        "compare only within one entry. Statistics are over successful runs; p95 is nearest-rank.",
    ]
    for e in entries:
        commit = f"`{e['commit']}`"
        if e.get("dirty"):
            files = e.get("dirty_files", [])
            folders = sorted({os.path.dirname(p) or p for p in files})
            commit += (", with uncommitted changes in the work tree"
                       + (f" ({len(files)} files in {', '.join(f'`{d}`' for d in folders)})"
                          if files else ""))
        title = TITLES[e["bench"]]
        if e["bench"] == "plan" and "chain" in e["result"]:
            title += f" ({e['result']['chain']})"  # arm, hip + arm, platform + hip + arm
        out += ["", "## " + title, "", "```", e["command"], "```", "",
                f"Commit {commit}, {e.get('date', 'date unknown')}, exit code "
                f"{num(e.get('exit_code'))}.", ""]
        out += RENDER[e["bench"]](e["result"])
    text = "\n".join(out) + "\n"
    if args.output:
        with open(args.output, "w", encoding="utf-8") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="what", required=True)
    rec = sub.add_parser("record", help="run one bench command and store its JSON",
                         usage="%(prog)s OUT.json [--commit C] [--keep-runs] -- COMMAND...")
    rec.add_argument("output", help="entry file to write")
    rec.add_argument("--commit", help="commit to record (default: git rev-parse HEAD)")
    rec.add_argument("--keep-runs", action="store_true",
                     help="bench grasp: keep the per-run summaries")
    ren = sub.add_parser("render", help="write the Markdown page from entry files")
    ren.add_argument("entries", nargs="+")
    ren.add_argument("--output", help="file to write (default: stdout)")
    argv = sys.argv[1:]
    command = []
    if "--" in argv:  # record's command: everything after the first --
        cut = argv.index("--")
        argv, command = argv[:cut], argv[cut + 1:]
    args = parser.parse_args(argv)
    args.command = command
    return record(args) if args.what == "record" else render(args)


if __name__ == "__main__":
    sys.exit(main())
