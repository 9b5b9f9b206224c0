#!/usr/bin/env python3
"""The study pipeline end to end on a tiny run (issue 6's tests):

- a merge of shards equals one unsharded run with the same seeds: the same
  jobs, and the same deterministic results (everything but the times);
- the OMPL benchmark logs of both are the same experiments and runs;
- the report builds from the merged tiny run;
- the runner refuses bad arguments with a message naming them.

  test_study.py --nncd build/bin/nncd
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PY = sys.executable
STUDY = os.path.join(ROOT, "tools", "study.py")
REPORT = os.path.join(ROOT, "tools", "report.py")

# Result fields that depend on the clock, not on the seed.
TIMED = {"time_s", "chi", "clock_overhead_ns", "timing_notes"}

failures = []


def check(cond, what):
    print(("ok    " if cond else "FAIL  ") + what)
    if not cond:
        failures.append(what)


def run(*argv, expect=0):
    proc = subprocess.run(list(argv), capture_output=True, text=True)
    if proc.returncode != expect:
        sys.exit(f"{' '.join(argv)}: exit {proc.returncode} (expected {expect})\n{proc.stdout}\n{proc.stderr}")
    return proc


def read_runs(path):
    with open(path) as f:
        lines = [json.loads(line) for line in f if line.strip()]
    return lines[0], {r["job"]["index"]: r for r in lines[1:]}


def deterministic(record):
    out = {"job": record["job"], "error": record.get("error")}
    if "result" in record:
        out["result"] = {k: v for k, v in record["result"].items() if k not in TIMED}
    return out


def log_summary(directory):
    """{file: [(planner line, run count)]}: what an OMPL log holds, not its times."""
    summary = {}
    for name in sorted(os.listdir(directory)):
        with open(os.path.join(directory, name)) as f:
            lines = f.read().splitlines()
        summary[name] = [(lines[i - 1], line) for i, line in enumerate(lines) if line.endswith(" runs")]
    return summary


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--nncd", default=os.path.join(ROOT, "build", "bin", "nncd"))
    args = ap.parse_args()
    nncd = os.path.abspath(args.nncd)

    with tempfile.TemporaryDirectory() as tmp:
        whole, shards = os.path.join(tmp, "whole"), os.path.join(tmp, "shards")
        common = [PY, STUDY, "--tiny", "--nncd", nncd]
        run(*common, "--jobs", "2", "--out", whole)
        run(*common, "--shard", "0/2", "--out", shards)
        run(*common, "--shard", "1/2", "--out", shards)
        shard_files = sorted(os.path.join(shards, f) for f in os.listdir(shards))
        check(len(shard_files) == 2, "two shard files written")

        merged_whole, merged_shards = os.path.join(tmp, "whole.jsonl"), os.path.join(tmp, "shards.jsonl")
        run(nncd, "merge", "--out", merged_whole, "--ompl-log", os.path.join(tmp, "log-whole"),
            os.path.join(whole, "runs.jsonl"))
        # Shards in reverse order: the merge sorts by job index.
        gbench = os.path.join(tmp, "runs.gbench.json")
        run(nncd, "merge", "--out", merged_shards, "--ompl-log", os.path.join(tmp, "log-shards"), "--gbench", gbench,
            *reversed(shard_files))

        head_w, jobs_w = read_runs(merged_whole)
        head_s, jobs_s = read_runs(merged_shards)
        check(head_w["manifest"] == head_s["manifest"], "shards and the whole run share the manifest")
        check(len(jobs_w) == head_w["jobs_total"] and sorted(jobs_w) == list(range(head_w["jobs_total"])),
              f"the whole run has every job ({len(jobs_w)} of {head_w['jobs_total']})")
        check(sorted(jobs_s) == sorted(jobs_w), "the merged shards have the same job indices")
        differing = [i for i in jobs_w if deterministic(jobs_w[i]) != deterministic(jobs_s.get(i, {"job": None}))]
        check(not differing, f"the merged shards' results equal the whole run's but for times"
                             f"{'' if not differing else ' (differ: ' + ', '.join(jobs_w[i]['job']['id'] for i in differing[:5]) + ')'}")
        errors = [r["job"]["id"] + ": " + r["error"] for r in jobs_w.values() if "error" in r]
        check(not errors, "no job failed" + ("" if not errors else f" ({'; '.join(errors[:3])})"))
        with open(merged_whole) as f:
            order = [json.loads(line)["job"]["index"] for line in list(f)[1:] if line.strip()]
        check(order == sorted(order), "the merged file lists jobs in index order")

        logs_w, logs_s = log_summary(os.path.join(tmp, "log-whole")), log_summary(os.path.join(tmp, "log-shards"))
        check(len(logs_w) > 0, f"OMPL logs written ({len(logs_w)})")
        check(logs_w == logs_s, "the OMPL logs of the shards hold the same experiments, planners and run counts")

        with open(gbench) as f:
            runs = json.load(f)["benchmarks"]
        check(len(runs) == len(jobs_s), f"Google Benchmark JSON: one run per job ({len(runs)})")
        by_point = {}
        for b in runs:
            by_point.setdefault(b["run_name"], []).append(b)
        check(all(sorted(b["repetition_index"] for b in bs) == list(range(len(bs))) and
                  all(b["repetitions"] == len(bs) for b in bs) for bs in by_point.values()),
              "Google Benchmark JSON: the seeds of a point are its repetitions")
        check(all("real_time" in b and b["time_unit"] == "s" and "chi" in b and "n_cd" in b for b in runs
                  if not b.get("error_occurred")), "Google Benchmark JSON: times and counters of every run")

        out = os.path.join(tmp, "report")
        run(PY, REPORT, "--runs", merged_shards, "--out", out, "--nncd", nncd)
        with open(os.path.join(out, "report.md")) as f:
            report = f.read()
        figures = os.listdir(os.path.join(out, "figures"))
        check(sum(f.endswith(".png") for f in figures) >= 10 and sum(f.endswith(".svg") for f in figures) >= 10,
              f"the report's figures, PNG and SVG ({len(figures)} files)")
        for heading in ("Fig. 1", "Fig. 3", "Table 2", "Fig. 4", "Fig. 5", "Table 3", "Fig. 6a", "Fig. 6b", "Fig. 7",
                        "Table 4", "Fig. 8", "Table 5", "Fig. 9b", "NN backend"):
            check(heading in report, f"the report has {heading}")

        bad = run(PY, STUDY, "--shard", "2/2", "--list", expect=2)
        check("--shard" in bad.stderr, "a bad --shard is refused, naming it")
        bad = run(PY, STUDY, "--only", "fig99", "--list", expect=2)
        check("fig99" in bad.stderr and "mplb_grid3d" in bad.stderr, "an unknown experiment is refused, listing the known")

    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
