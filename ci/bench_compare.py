#!/usr/bin/python3
"""Machine-independent counter check for ci/bench-compare.

    bench_compare.py check  BASELINE.json RUN.json   exit 1 on a regression
    bench_compare.py update BASELINE.json RUN.json   report, then RUN -> BASELINE

Both files are Google Benchmark JSON (--benchmark_out). Times are compared by
compare.py and never fail here: these machines are noisy. What fails:

  * a benchmark of the baseline that the run does not have (or that reported
    an error in the run);
  * a machine-independent counter of the baseline (MACHINE_INDEPENDENT below,
    and every counter named n_*) that is missing from the run or moved by more
    than TOLERANCE relative.

Benchmarks and counters that are new in the run are listed, not failed on.

With repetitions, each counter is the median over the per-repetition
("iteration") entries of a benchmark; aggregate entries (_mean, _median, ...)
are ignored, so one and many repetitions are compared the same way.

Counters are compared as Google Benchmark reports them, so a counter meant to
be checked here must not depend on the iteration count: report it per
iteration (benchmark::Counter::kAvgIterations) or as a fixed quantity of one
iteration's work, never as a total over all iterations.
"""

import json
import math
import statistics
import sys

TOLERANCE = 0.10

MACHINE_INDEPENDENT = {
    "dist_evals", "reported", "nodes_visited", "n_nn", "n_knn", "n_rnn", "n_ap",
    "n_cd", "n_lp", "n_lp_a", "n_lp_b", "n_cd_in_lp",
    # CD/LP: answers and work on a fixed pose pool (mismatches with the peer must stay 0).
    "valid", "narrow_phase", "mismatches", "cleared", "proven_contact",
}

# Keys of a benchmark entry that are not user counters.
STANDARD_KEYS = {
    "name", "family_index", "per_family_instance_index", "run_name", "run_type",
    "repetitions", "repetition_index", "threads", "iterations", "real_time",
    "cpu_time", "time_unit", "aggregate_name", "aggregate_unit", "error_occurred",
    "error_message", "label", "bytes_per_second", "items_per_second", "big_o",
    "rms", "complexity_n",
}

UPDATE_HINT = """\
If this change is intended, regenerate the baseline and commit it together with
the change, saying in the commit message which counters moved and why:

    ci/bench-compare --update
"""


def is_machine_independent(counter):
    return counter in MACHINE_INDEPENDENT or counter.startswith("n_")


def load(path):
    """run_name -> {"counters": {name: median value}, "errors": [...]}."""
    with open(path) as f:
        data = json.load(f)
    runs = {}
    for entry in data.get("benchmarks", []):
        if entry.get("run_type", "iteration") != "iteration":
            continue  # aggregates: recomputed below from the repetitions
        name = entry.get("run_name", entry["name"])
        run = runs.setdefault(name, {"values": {}, "errors": []})
        if entry.get("error_occurred"):
            run["errors"].append(entry.get("error_message", "error"))
            continue
        for key, value in entry.items():
            if key in STANDARD_KEYS or not isinstance(value, (int, float)) or isinstance(value, bool):
                continue
            run["values"].setdefault(key, []).append(float(value))
    for run in runs.values():
        run["counters"] = {k: statistics.median(v) for k, v in run.pop("values").items()}
    return runs


def relative_change(base, new):
    if base == new:
        return 0.0
    if base == 0.0:
        return math.inf
    return (new - base) / abs(base)


def fmt(x):
    return f"{x:.6g}"


def compare(baseline_path, run_path):
    """Prints the report; returns the list of failures."""
    base = load(baseline_path)
    run = load(run_path)
    failures = []
    moved = []   # (benchmark, counter, base, new, rel) within tolerance but not equal
    new_counters = []
    checked = 0

    for name in sorted(base):
        if name not in run:
            failures.append(f"{name}: in the baseline but not in this run")
            continue
        if run[name]["errors"]:
            failures.append(f"{name}: reported an error: {'; '.join(run[name]['errors'])}")
            continue
        b_counters = base[name]["counters"]
        r_counters = run[name]["counters"]
        for counter in sorted(b_counters):
            if not is_machine_independent(counter):
                continue
            checked += 1
            if counter not in r_counters:
                failures.append(f"{name}: counter {counter} is in the baseline but not in this run")
                continue
            b, r = b_counters[counter], r_counters[counter]
            rel = relative_change(b, r)
            if abs(rel) > TOLERANCE:
                failures.append(f"{name}: {counter} {fmt(b)} -> {fmt(r)} "
                                f"({rel:+.1%}, tolerance {TOLERANCE:.0%})")
            elif rel != 0.0:
                moved.append((name, counter, b, r, rel))
        for counter in sorted(r_counters):
            if is_machine_independent(counter) and counter not in b_counters:
                new_counters.append(f"{name}: {counter} = {fmt(r_counters[counter])}")

    new_benchmarks = sorted(set(run) - set(base))
    run_errors = [f"{n}: {'; '.join(run[n]['errors'])}" for n in new_benchmarks if run[n]["errors"]]

    print(f"Machine-independent counters: {checked} checked over {len(base)} baseline benchmarks "
          f"(tolerance {TOLERANCE:.0%} relative).")
    if moved:
        print("Moved within tolerance:")
        for name, counter, b, r, rel in moved:
            print(f"  {name}: {counter} {fmt(b)} -> {fmt(r)} ({rel:+.2%})")
    if new_benchmarks:
        print("New benchmarks, not in the baseline (not checked; `ci/bench-compare --update` adds them):")
        for name in new_benchmarks:
            print(f"  {name}")
    if new_counters:
        print("New machine-independent counters, not in the baseline (not checked):")
        for line in new_counters:
            print(f"  {line}")
    failures.extend(f"{line} (new benchmark)" for line in run_errors)
    return failures


def main(argv):
    if len(argv) != 4 or argv[1] not in ("check", "update"):
        print(__doc__, file=sys.stderr)
        return 2
    mode, baseline_path, run_path = argv[1:]

    try:
        with open(run_path) as f:
            run_data = json.load(f)
    except (OSError, ValueError) as e:
        print(f"bench_compare: cannot read the run {run_path}: {e}", file=sys.stderr)
        return 1
    if not run_data.get("benchmarks"):
        print(f"bench_compare: {run_path} has no benchmarks: is the filter right?", file=sys.stderr)
        return 1

    have_baseline = True
    try:
        load(baseline_path)
    except (OSError, ValueError) as e:
        have_baseline = False
        if mode == "check":
            print(f"bench_compare: FAIL: cannot read the baseline {baseline_path}: {e}\n"
                  f"Create it with:\n\n    ci/bench-compare --update\n", file=sys.stderr)
            return 1

    if mode == "update":
        if have_baseline:
            print(f"Changes from the old baseline {baseline_path}:")
            failures = compare(baseline_path, run_path)
            for line in failures:
                print(f"  {line}")
        with open(baseline_path, "w") as f:
            json.dump(run_data, f, indent=2)
            f.write("\n")
        print(f"bench_compare: wrote {baseline_path} ({len(load(baseline_path))} benchmarks). "
              "Commit it with the change that moved it and say why.")
        return 0

    failures = compare(baseline_path, run_path)
    if failures:
        print(f"\nbench_compare: FAIL: {len(failures)} machine-independent regression(s) "
              f"against {baseline_path}:")
        for line in failures:
            print(f"  {line}")
        print()
        print(UPDATE_HINT)
        return 1
    print("bench_compare: OK: every machine-independent counter of the baseline is within "
          f"{TOLERANCE:.0%}.")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
