#!/usr/bin/env python3
"""tools/calibrate_auto.py on synthetic NN_Grow rows with known prices:

- rows whose times are made from chosen prices (a distance's time per
  space; a node visit costing plane node cost distances, or box node cost
  / (state size + 6); the bounded scan's pass bound_cost per state in products with SO(3),
  l2_bound_cost in R^d): the tool
  recovers each price, per kind, as the median over its rows;
- rows below --min-n are left out, a row without linear's counters is
  reported as skipped;
- bad input (no rows, a file that is not JSON, a space it cannot read)
  exits non-zero naming it.

  test_calibrate_auto.py
"""

import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOOL = os.path.join(ROOT, "tools", "calibrate_auto.py")
PLANE, BOX, BOUND, L2_BOUND = 9.5, 45.0, 0.3, 0.45
# space: (state size, ns per distance, kd dist_evals and nodes per step)
SPACES = {"R3": (3, 2.5, 40, 20), "R9": (9, 3.5, 600, 200), "SE3": (7, 20.0, 60, 30),
          "SE3^2": (14, 40.0, 150, 60), "SO3": (4, 15.0, 50, 25)}


def rows(spec, n, skew=1.0):
    size, dist_ns, kd_evals, kd_nodes = SPACES[spec]
    lin_evals = float(n)  # a scan step passes over about n states (two queries at n / 2)
    node = BOX / (size + 6.0) if "SO3" in spec or "SE3" in spec else PLANE
    steps = {
        "linear": (dist_ns * lin_evals, lin_evals, 0.0),
        "kd_tree": (dist_ns * (kd_evals + node * kd_nodes) * skew, kd_evals, kd_nodes),
        "auto_scan": (dist_ns * (5.0 + (BOUND if "SE3" in spec else L2_BOUND) * lin_evals), 5.0, 0.0),
    }
    out = []
    for backend, (ns_per_step, evals, nodes) in steps.items():
        if backend == "auto_scan" and not (spec.startswith("SE3") or spec.startswith("R")):
            continue
        for rep in range(3):
            name = f"NN_Grow/{backend}/{spec}/n:{n}"
            out.append({"name": name, "run_name": name, "run_type": "iteration", "repetition_index": rep,
                        "real_time": ns_per_step * n * (1 + 0.001 * rep) / 1e6, "time_unit": "ms",
                        "dist_evals": evals, "nodes_visited": nodes})
    return out


def run(args):
    return subprocess.run([sys.executable, TOOL] + args, capture_output=True, text=True)


def main():
    failures = []

    def check(cond, what):
        if not cond:
            failures.append(what)

    bench = {"benchmarks": []}
    for spec in SPACES:
        for n in (1000, 3000):
            bench["benchmarks"] += rows(spec, n)
    bench["benchmarks"] += rows("R3", 100, skew=50.0)  # below --min-n: would spoil the median if read
    no_counters = rows("R9", 10000)
    for row in no_counters:
        row.pop("dist_evals")
    bench["benchmarks"] += no_counters
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "grow.json")
        with open(path, "w") as f:
            json.dump(bench, f)
        res = run([path])
        check(res.returncode == 0, f"exit {res.returncode}: {res.stderr}")
        check("R9          10000  skipped" in res.stdout, f"R9 n=10000 not reported as skipped: {res.stdout}")
        check(not any(line.split()[:2] == ["R3", "100"] for line in res.stdout.splitlines()),
              f"R3 n=100 priced below --min-n: {res.stdout}")
        option = [line for line in res.stdout.splitlines() if line.startswith("--nn-option")]
        check(len(option) == 1, f"no options line: {res.stdout}")
        if option:
            values = {k: float(v) for k, v in (part.split("=") for part in option[0].split() if "=" in part)}
            for name, want in (("plane_node_cost", PLANE), ("box_node_cost", BOX), ("bound_cost", BOUND),
                               ("l2_bound_cost", L2_BOUND)):
                got = values.get(name, float("nan"))
                check(abs(got - want) < 0.01 * want, f"{name}: {got}, expected {want}")

        euclidean_only = os.path.join(tmp, "r3.json")
        with open(euclidean_only, "w") as f:
            json.dump({"benchmarks": rows("R3", 1000)}, f)
        res = run([euclidean_only])
        check(res.returncode == 0 and "box_node_cost: no rows of its kind" in res.stdout,
              f"R3 only: {res.returncode} {res.stdout}")

        empty = os.path.join(tmp, "empty.json")
        with open(empty, "w") as f:
            json.dump({"benchmarks": []}, f)
        res = run([empty])
        check(res.returncode != 0 and "no NN_Grow" in res.stderr, f"empty: {res.returncode} {res.stderr}")
        bad = os.path.join(tmp, "bad.json")
        with open(bad, "w") as f:
            f.write("{not json")
        res = run([bad])
        check(res.returncode != 0 and "bad.json" in res.stderr, f"bad json: {res.returncode} {res.stderr}")
        odd = os.path.join(tmp, "odd.json")
        name = "NN_Grow/linear/Q7/n:1000"
        with open(odd, "w") as f:
            json.dump({"benchmarks": [{"name": name, "run_name": name, "real_time": 1.0, "time_unit": "ms",
                                       "dist_evals": 10.0, "nodes_visited": 0.0},
                                      {"name": name.replace("linear", "kd_tree"),
                                       "run_name": name.replace("linear", "kd_tree"), "real_time": 1.0,
                                       "time_unit": "ms", "dist_evals": 10.0, "nodes_visited": 3.0}]}, f)
        res = run([odd])
        check(res.returncode != 0 and "Q7" in res.stderr, f"unreadable space: {res.returncode} {res.stderr}")

    for f in failures:
        print("FAIL:", f)
    print("test_calibrate_auto:", "FAILED" if failures else "ok")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
