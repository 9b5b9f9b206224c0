#!/usr/bin/env python3
"""The study pipeline end to end on a tiny run:

- a merge of shards equals one unsharded run with the same seeds: the same
  jobs, and the same deterministic results (everything but the times);
- the OMPL benchmark logs of both are the same experiments and runs, and all
  of them load into one SQLite database as OMPL's readBenchmarkLog (Planner
  Arena's loader) loads them;
- a run killed with SIGKILL and started again with the same command keeps
  its finished jobs, drops a torn last line, runs only the rest, and merges
  to the uninterrupted run's results;
- the report of merged shards names the machine and build they ran on;
- the report builds from the merged tiny run;
- the runner refuses bad arguments with a message naming them.

  test_study.py --nncd build/bin/nncd
"""

import argparse
import json
import os
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time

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


def load_ompl_logs(paths):
    """The logs in one SQLite database, the way OMPL 1.5's readBenchmarkLog
    (ompl_benchmark_statistics.py) fills it: a planner_<name> table per
    planner, a column per run property named by its words joined with '_',
    added with ALTER TABLE when a later log brings one the table lacks (by a
    case-sensitive look-up, while SQLite's column names ignore case: two
    names differing only in case fail there). Returns (connection, {(log,
    planner): runs the log says it has})."""
    db = sqlite3.connect(":memory:")
    c = db.cursor()
    c.execute("CREATE TABLE experiments (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512), totaltime REAL, "
              "timelimit REAL, memorylimit REAL, runcount INTEGER, version VARCHAR(128), hostname VARCHAR(1024), "
              "cpuinfo TEXT, date DATETIME, seed INTEGER, setup TEXT)")
    c.execute("CREATE TABLE planner_configs (id INTEGER PRIMARY KEY AUTOINCREMENT, planner_name VARCHAR(512) NOT NULL, "
              "settings TEXT)")
    c.execute("CREATE TABLE enums (name VARCHAR(512), value INTEGER, description TEXT, PRIMARY KEY (name, value))")
    expected = {}
    for path in paths:
        with open(path) as f:
            lines = iter(f.read().split("\n"))
        version = next(lines).split()[-1]
        name = next(lines).split()[-1]
        for _ in range(int(next(lines).split()[0])):  # experiment properties
            next(lines)
        host = next(lines).split()[-1]
        date = " ".join(next(lines).split()[2:])
        blocks = []
        for _ in range(2):  # <<<| setup |>>> and <<<| cpu info |>>>
            assert next(lines).startswith("<<<|"), path
            block = []
            for line in lines:
                if line.startswith("|>>>"):
                    break
                block.append(line)
            blocks.append("\n".join(block))
        seed, limit, memory, runs, total = (next(lines).split()[0] for _ in range(5))
        for _ in range(int(next(lines).split()[0])):  # enums
            enum = next(lines).split("|")
            for value, description in enumerate(enum[1:]):
                c.execute("INSERT OR IGNORE INTO enums VALUES (?, ?, ?)", (enum[0], value, description))
        c.execute("INSERT INTO experiments VALUES (?,?,?,?,?,?,?,?,?,?,?,?)",
                  (None, name, float(total), float(limit), float(memory), int(float(runs)), version, host, blocks[1],
                   date, int(seed), blocks[0]))
        experiment = c.lastrowid
        for _ in range(int(next(lines).split()[0])):  # planners
            planner = next(lines)
            settings = "".join(next(lines) + ";" for _ in range(int(next(lines).split()[0])))
            c.execute("INSERT INTO planner_configs VALUES (?, ?, ?)", (None, planner, settings))
            planner_id = c.lastrowid
            properties = {}
            for _ in range(int(next(lines).split()[0])):
                words = next(lines).split()
                properties["_".join(words[:-1])] = words[-1]
            table = f"planner_{planner}"
            c.execute(f"CREATE TABLE IF NOT EXISTS `{table}` (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid "
                      "INTEGER, plannerid INTEGER" + "".join(f", {k} {v}" for k, v in properties.items()) + ")")
            have = [d[0] for d in c.execute(f"SELECT * FROM `{table}`").description]
            for column, kind in properties.items():
                if column not in have:
                    c.execute(f"ALTER TABLE `{table}` ADD {column} {kind}")
            count = int(next(lines).split()[0])
            expected[(path, planner)] = count
            for _ in range(count):
                values = [None if not x else float(x) for x in next(lines).split("; ")[:-1]]
                c.execute(f"INSERT INTO `{table}` (experimentid, plannerid, {', '.join(properties)}) VALUES "
                          f"({', '.join('?' * (len(values) + 2))})", [experiment, planner_id, *values])
            assert next(lines) == ".", f"{path}: planner {planner}: expected '.' after the runs"
    db.commit()
    return db, expected


def runs_in_db(db, expected):
    """{(log, planner): rows} from the database, to compare with expected."""
    got = {}
    names = sorted({path for path, _ in expected})
    for (path, planner) in expected:
        experiment = names.index(path) + 1  # experiments were inserted in path order
        got[(path, planner)] = db.execute(f"SELECT count(*) FROM `planner_{planner}` WHERE experimentid = ? AND "
                                          "plannerid IN (SELECT id FROM planner_configs WHERE planner_name = ?)",
                                          (experiment, planner)).fetchone()[0]
    return got


def line_count(path):
    try:
        with open(path) as f:
            return sum(1 for line in f if line.endswith("\n"))
    except OSError:
        return 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--nncd", default=os.path.join(ROOT, "build", "bin", "nncd"))
    args = ap.parse_args()
    nncd = os.path.abspath(args.nncd)

    # Every component the study's jobs name is in the binary's registry
    # (`nncd list --json`), and a name that is not is reported, not run.
    sys.path.insert(0, os.path.join(ROOT, "tools"))
    import study
    registry = study.read_registry(nncd)
    full_jobs = study.enumerate_jobs("full") + study.enumerate_jobs("quick")
    check(study.unregistered_names(registry, full_jobs) == [], "every planner, backend, connection, checker and "
          "scenario of the full and quick studies is registered in nncd")
    fake = study.Job("x", {}, 1, ["plan", "--planner", "prm", "--nn", "kd_tree", "--scenario", "maze:seed=1"],
                     "x", "x", 1)
    check(study.unregistered_names(registry, [fake]) == ["--planner prm", "--scenario maze:seed=1"],
          "unregistered names in a job are reported")

    # --omplapp DIR: the single-robot cubicles jobs plan on DIR/3D/cubicles.cfg
    # (here the fixture in OMPL.app's layout), every other job as without it.
    fixture = os.path.join(ROOT, "tests", "data", "omplapp")
    cfg = os.path.abspath(os.path.join(fixture, "3D", "cubicles.cfg"))
    with_dir, without = study.enumerate_jobs("quick", omplapp=fixture), study.enumerate_jobs("quick")
    on_cfg = [j for j in with_dir if "--problem" in j.argv]
    check({j.experiment for j in on_cfg} == {"rrt_star_cubicles_d", "rrt_star_cubicles_res",
                                             "rrt_star_cubicles_res_ompl", "lazy_sprm_star_cost",
                                             "lazy_sprm_star_cost_eta", "lazy_sprm_star_cost_ompl",
                                             "rrt_star_cubicles_d_ompl"},
          "--omplapp: Fig. 8, Fig. 9b and Figs. 4-5 (furnished) plan on OMPL.app's cubicles.cfg")
    check(all(j.argv[j.argv.index("--problem") + 1] == cfg and "--scenario" not in j.argv for j in on_cfg) and
          all(("--copies" in j.argv) == (j.point["robots"] > 1) and
              ("--copies" not in j.argv or j.argv[j.argv.index("--copies") + 1] == str(j.point["robots"]))
              for j in on_cfg if "robots" in j.point),
          "--omplapp: those jobs name the file, with l copies of its robot where l > 1")
    check(len(with_dir) == len(without) and not any("--problem" in j.argv for j in without) and
          [j.argv for j in with_dir if "--problem" not in j.argv] ==
          [j.argv for j in without if j.id in {k.id for k in with_dir if "--problem" not in k.argv}],
          "--omplapp: the same jobs otherwise, and none on a file without it")
    missing = run(PY, STUDY, "--list", "--omplapp", os.path.join(ROOT, "tests", "data"), expect=1)
    check("no 3D/cubicles.cfg there" in missing.stderr, "--omplapp without 3D/cubicles.cfg is refused, naming it")

    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "omplapp")
        run(PY, STUDY, "--tiny", "--only", "rrt_star_cubicles_d,rrt_star_cubicles_res,lazy_sprm_star_cost",
            "--omplapp", fixture,
            "--nncd", nncd, "--jobs", "2", "--out", out)
        head, jobs = read_runs(os.path.join(out, "runs.jsonl"))
        scenes = {r["result"]["scenario"] for r in jobs.values() if "result" in r}
        check(head.get("omplapp") == os.path.abspath(fixture) and not any("error" in r for r in jobs.values()) and
              cfg in scenes, f"--omplapp: a tiny run plans on the file and records it ({sorted(scenes)})")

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
        log_dir = os.path.join(tmp, "log-shards")
        log_paths = sorted(os.path.join(log_dir, name) for name in os.listdir(log_dir))
        try:
            db, expected = load_ompl_logs(log_paths)
            got = runs_in_db(db, expected)
            check(got == expected and sum(got.values()) == len(jobs_s),
                  f"all {len(log_paths)} OMPL logs load into one SQLite database as readBenchmarkLog loads them, "
                  f"with every run ({sum(got.values())} of {len(jobs_s)} jobs)")
        except (sqlite3.Error, AssertionError, StopIteration, ValueError) as e:
            check(False, f"all OMPL logs load into one SQLite database as readBenchmarkLog loads them ({e})")

        # Resume: kill a run mid-way (SIGKILL to its process group: the
        # runner and the job it is running), tear its last line, start it
        # again with the same command.
        resumed = os.path.join(tmp, "resumed")
        runs_file = os.path.join(resumed, "runs.jsonl")
        command = [*common, "--jobs", "1", "--out", resumed]
        proc = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                start_new_session=True)
        deadline = time.monotonic() + 300
        while line_count(runs_file) < 4 and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        with open(runs_file) as f:
            before = [line for line in f.read().split("\n")[1:] if line.strip()]
        check(0 < len(before) < head_w["jobs_total"], f"the killed run had finished some jobs ({len(before)} of "
                                                      f"{head_w['jobs_total']})")
        with open(runs_file, "a") as f:
            f.write('{"job": {"index": 0, "id": "torn')  # a line cut short by the kill
        again = run(*command)
        check("torn" in again.stderr and f"{len(before)} finished job(s) kept" in again.stderr,
              "the second run says what it kept and that it dropped the torn line")
        head_r, jobs_r = read_runs(runs_file)
        with open(runs_file) as f:
            after = [line.rstrip("\n") for line in list(f)[1:] if line.strip()]
        check(after[:len(before)] == before, "the finished jobs are kept as they were (not run again)")
        check(sorted(jobs_r) == sorted(jobs_w) and len(after) == len(jobs_w),
              f"after the resume every job is there once ({len(after)} of {len(jobs_w)})")
        merged_resumed = os.path.join(tmp, "resumed.jsonl")
        run(nncd, "merge", "--out", merged_resumed, runs_file)
        _, jobs_m = read_runs(merged_resumed)
        differing = [i for i in jobs_w if deterministic(jobs_w[i]) != deterministic(jobs_m.get(i, {"job": None}))]
        check(not differing, "the resumed run merges to the uninterrupted run's results but for times")
        again = run(*command)
        check("0 of" in again.stderr, "a finished run started again runs nothing")
        fresh_stderr = run(*command, "--fresh").stderr
        check(f"{head_w['jobs_total']} of {head_w['jobs_total']} jobs to run" in fresh_stderr,
              "--fresh runs every job again")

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
        machine = head_s["merged_from"][0]["machine"]
        check(f"- Machine: {machine['host']}, {machine['cpu']}" in report and "Machine: ?" not in report and
              "commit `?`" not in report, "the report of merged shards names their machine and build")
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
