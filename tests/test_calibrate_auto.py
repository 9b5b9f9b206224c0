#!/usr/bin/env python3
"""tools/calibrate_auto.py on synthetic NN_Grow rows with known crossovers:

- step costs of scan and tree cross at a chosen n in each space; the tool
  finds each crossover within the interpolation's error and fits the model
  n*(d) = scale * 2^(exponent d) through them;
- a space where the tree wins at every size is reported, not fitted;
- bad input (no rows, a file that is not JSON) exits non-zero naming it.

  test_calibrate_auto.py --nncd build/bin/nncd
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOOL = os.path.join(ROOT, "tools", "calibrate_auto.py")
SIZES = [100, 300, 1000, 3000, 10000]


def growth(step_cost, n):
    """T(n) of a growth whose step at size i costs step_cost(i)."""
    return sum(step_cost(i) for i in range(1, n))


def rows(spec, crossover):
    # A scan step costs i, a tree step sqrt(crossover i): they meet at
    # i = crossover.
    out = []
    for n in SIZES:
        for backend, cost in (("linear", lambda i: float(i)), ("kd_tree", lambda i: math.sqrt(crossover * i))):
            for rep in range(3):
                name = f"NN_Grow/{backend}/{spec}/n:{n}"
                out.append({"name": name, "run_name": name, "run_type": "iteration", "repetition_index": rep,
                            "real_time": growth(cost, n) * (1 + 0.001 * rep), "time_unit": "ns"})
    return out


def run(args):
    return subprocess.run([sys.executable, TOOL] + args, capture_output=True, text=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--nncd", required=True)
    nncd = ap.parse_args().nncd
    failures = []

    def check(cond, what):
        if not cond:
            failures.append(what)

    # d = 3 and d = 6 with crossovers 400 and 2,000: exponent log2(5) / 3.
    bench = {"benchmarks": rows("R3", 400) + rows("R6", 2000) + rows("R2", 50)}
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "grow.json")
        with open(path, "w") as f:
            json.dump(bench, f)
        res = run([path, "--nncd", nncd])
        check(res.returncode == 0, f"exit {res.returncode}: {res.stderr}")
        table = {line.split()[0]: line.split() for line in res.stdout.splitlines() if line.startswith("R")}
        for spec, want in (("R3", 400), ("R6", 2000)):
            got = float(table.get(spec, [0, 0, "nan"])[2])
            check(abs(math.log(got / want)) < math.log(1.5), f"{spec}: crossover {got}, expected about {want}")
        check("tree wins at every size" in " ".join(table.get("R2", [])), f"R2 not reported as below: {res.stdout}")
        option = [line for line in res.stdout.splitlines() if line.startswith("--nn-option")]
        check(len(option) == 1, f"no options line: {res.stdout}")
        if option:
            values = dict(part.split("=") for part in option[0].split() if "=" in part)
            exponent, scale = float(values["crossover_exponent"]), float(values["crossover_scale"])
            check(abs(exponent - math.log2(5) / 3) < 0.15, f"exponent {exponent}")
            check(abs(math.log(scale * 2 ** (exponent * 3) / 400)) < math.log(1.5), f"scale {scale} at d = 3")

        empty = os.path.join(tmp, "empty.json")
        with open(empty, "w") as f:
            json.dump({"benchmarks": []}, f)
        res = run([empty, "--nncd", nncd])
        check(res.returncode != 0 and "no NN_Grow" in res.stderr, f"empty: {res.returncode} {res.stderr}")
        bad = os.path.join(tmp, "bad.json")
        with open(bad, "w") as f:
            f.write("{not json")
        res = run([bad, "--nncd", nncd])
        check(res.returncode != 0 and "bad.json" in res.stderr, f"bad json: {res.returncode} {res.stderr}")

    for f in failures:
        print("FAIL:", f)
    print("test_calibrate_auto:", "FAILED" if failures else "ok")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
