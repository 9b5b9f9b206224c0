#!/usr/bin/env python3
"""Fits the `auto` NN backend's crossover to this machine from bench's NN_Grow.

`auto` (lib/include/nncd/nn/auto_index.hpp) scans linearly while the index
holds fewer than n*(d) = max(min_tree_size, crossover_scale *
2^(crossover_exponent d)) states and answers from a kd-tree above. This tool
reads a Google Benchmark JSON of the NN_Grow family (the RRT* access pattern
from an empty index) with the linear and kd_tree rows at two or more sizes
per space, finds for each space the size where a kd-tree step becomes cheaper
than a scan step, and fits the model's two parameters to those sizes:

  build/bin/bench --benchmark_filter='NN_Grow/(linear|kd_tree)/(R3|R6|R9|SO3|SE3)/n:[0-9]{3,5}$' \\
      --benchmark_min_time=0.05 --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true \\
      --benchmark_out=grow.json --benchmark_out_format=json
  tools/calibrate_auto.py grow.json --nncd build/bin/nncd

The cost of one step at size n is the marginal time of a growth, (T(n2) -
T(n1)) / (n2 - n1) between consecutive sizes, taken at the geometric middle
of the two; the crossover is where log(kd step / scan step) crosses zero,
interpolated in log n. A space where one structure wins at every size bounds
the crossover only and is reported but not fitted. Prints the per-space
crossovers and the options (`--nn-option crossover_scale=... --nn-option
crossover_exponent=...`); exits 1 when no space has a crossover inside its
sizes.
"""
import argparse
import json
import math
import re
import statistics
import subprocess
import sys

NAME = re.compile(r"^NN_Grow/(linear|kd_tree)/(.+)/n:(\d+)$")
UNIT_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def growth_times(bench):
    """{spec: {backend: {n: median ns per growth}}} from a bench JSON."""
    runs = {}
    for b in bench.get("benchmarks", []):
        if b.get("run_type") == "aggregate" or b.get("error_occurred"):
            continue
        m = NAME.match(b.get("run_name", b["name"]))
        if not m:
            continue
        backend, spec, n = m.group(1), m.group(2), int(m.group(3))
        ns = b["real_time"] * UNIT_NS[b.get("time_unit", "ns")]
        runs.setdefault(spec, {}).setdefault(backend, {}).setdefault(n, []).append(ns)
    return {spec: {be: {n: statistics.median(v) for n, v in by_n.items()} for be, by_n in per.items()}
            for spec, per in runs.items()}


def step_costs(times):
    """[(n_mid, ns per step)] between consecutive sizes of one backend."""
    sizes = sorted(times)
    out = []
    for a, b in zip(sizes, sizes[1:]):
        out.append((math.sqrt(a * b), max(times[b] - times[a], 1e-9) / (b - a)))
    return out


def crossover(per_backend):
    """(n_c, kind): kind "fit" inside the sizes, "below" / "above" when the
    tree wins / loses at every size measured, None without both backends."""
    if "linear" not in per_backend or "kd_tree" not in per_backend:
        return None, None
    common = sorted(set(per_backend["linear"]) & set(per_backend["kd_tree"]))
    if len(common) < 2:
        return None, None
    lin = step_costs({n: per_backend["linear"][n] for n in common})
    kd = step_costs({n: per_backend["kd_tree"][n] for n in common})
    logs = [(math.log(n), math.log(k / s)) for (n, s), (_, k) in zip(lin, kd)]
    if logs[0][1] <= 0:
        return math.exp(logs[0][0]), "below"
    for (x0, y0), (x1, y1) in zip(logs, logs[1:]):
        if y0 > 0 >= y1:
            return math.exp(x0 + (x1 - x0) * y0 / (y0 - y1)), "fit"
    return math.exp(logs[-1][0]), "above"


def dimension(nncd, spec):
    res = subprocess.run([nncd, "radius", "--space", spec, "--n", "2"], capture_output=True, text=True)
    if res.returncode != 0:
        raise SystemExit(f"calibrate_auto: '{nncd} radius --space {spec}' failed: {res.stderr.strip()}")
    return json.loads(res.stdout)["dimension"]


def fit(points, default_exponent):
    """log2 n_c = log2 scale + exponent d, least squares over the largest
    crossover of each dimension (spaces of one d differ by their distance's
    cost, SE3 against R6; the largest keeps auto from building a tree that
    is slower than the scan anywhere); one dimension keeps the default
    exponent."""
    largest = {}
    for d, n in points:
        largest[d] = max(n, largest.get(d, 0.0))
    ds = sorted(largest)
    ys = [math.log2(largest[d]) for d in ds]
    if len(ds) >= 2:
        md, my = statistics.fmean(ds), statistics.fmean(ys)
        exponent = sum((d - md) * (y - my) for d, y in zip(ds, ys)) / sum((d - md) ** 2 for d in ds)
    else:
        exponent = default_exponent
    scale = 2 ** statistics.fmean(y - exponent * d for d, y in zip(ds, ys))
    return scale, exponent


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bench_json", help="Google Benchmark JSON with NN_Grow/linear and NN_Grow/kd_tree rows")
    ap.add_argument("--nncd", default="build/bin/nncd", help="the nncd binary (for each space's dimension)")
    ap.add_argument("--default-exponent", type=float, default=1.24,
                    help="the exponent kept when the crossovers span one dimension only")
    args = ap.parse_args(argv)
    try:
        with open(args.bench_json) as f:
            bench = json.load(f)
    except (OSError, ValueError) as e:
        raise SystemExit(f"calibrate_auto: {args.bench_json}: {e}")
    per_space = growth_times(bench)
    if not per_space:
        raise SystemExit(f"calibrate_auto: {args.bench_json}: no NN_Grow/linear or NN_Grow/kd_tree rows")
    points = []
    print(f"{'space':12s} {'d':>3s} {'crossover n':>12s}  kind")
    for spec in sorted(per_space):
        n_c, kind = crossover(per_space[spec])
        if kind is None:
            print(f"{spec:12s} {'':>3s} {'':>12s}  skipped (needs linear and kd_tree at two sizes or more)")
            continue
        d = dimension(args.nncd, spec)
        note = {"fit": "fitted", "below": "tree wins at every size (n_c below)",
                "above": "scan wins at every size (n_c above)"}[kind]
        print(f"{spec:12s} {d:3d} {n_c:12.0f}  {note}")
        if kind == "fit":
            points.append((d, n_c))
    if not points:
        print("calibrate_auto: no space has its crossover inside the sizes measured", file=sys.stderr)
        return 1
    scale, exponent = fit(points, args.default_exponent)
    print(f"\nn*(d) = {scale:.4g} * 2^({exponent:.4g} d) over {len(points)} spaces")
    print(f"--nn-option crossover_scale={scale:.4g} --nn-option crossover_exponent={exponent:.4g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
