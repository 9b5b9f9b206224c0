#!/usr/bin/env python3
"""Fits the `auto` NN backend's cost model to this machine from bench's NN_Grow.

`auto` (lib/include/nncd/nn/auto_index.hpp) scans, and from min_tree_size
states tries a kd-tree: the tree stays if its counted work on the next
queries, dist_evals + nodes_visited * node_cost (node_cost = plane_node_cost
for split-plane bounds, box_node_cost / (state size + 6) for tight boxes), is below
what the scan would have counted, n states per query (bound_cost * n where
the scan bounds states first: products with an SO(3) atom; l2_bound_cost * n
in R^d). Its four prices are in distance evaluations, so they do not depend on how fast the
machine is, only on how its costs relate. This tool reads a Google Benchmark
JSON of the NN_Grow family (RRT*'s pattern from an empty index: nearest,
R-NN, insert) with the linear, kd_tree and auto_scan (auto held to its scan)
rows and their counters, and prices each row:

  D          = linear's time per step / its distance evaluations per step
  node cost  = (kd_tree's time per step / D - its dist_evals) / its nodes_visited,
               times (state size + 6) for box_node_cost
  bound_cost = (auto_scan's time per step / D - its dist_evals)
               / linear's dist_evals (the states a scan step passes over)

then takes the median of each over the rows of its kind: plane_node_cost
over spaces without SO(3) (split-plane bounds), box_node_cost over spaces
with it (tight boxes), bound_cost over products with SO(3), l2_bound_cost
over R^d (a distance there is cheap itself, so its pass costs more of one). Rows below
--min-n states are left out (a growth that small is mostly the first,
nearly empty steps); the default, 300, keeps the sizes auto's trials are
made at (150-600 states).

  build/bin/bench --benchmark_filter='NN_Grow/(linear|kd_tree|auto_scan)/(R3|R6|R9|R16|SE3|SE3\\^2|SE3\\^4)/n:(300|1000)$' \\
      --benchmark_min_time=0.05 --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true \\
      --benchmark_out=grow.json --benchmark_out_format=json
  tools/calibrate_auto.py grow.json

Prints the per-row prices and the options (`--nn-option plane_node_cost=...
--nn-option box_node_cost=... --nn-option bound_cost=... --nn-option l2_bound_cost=...`); exits 1 when no
row can be priced.
"""
import argparse
import json
import re
import statistics
import sys

NAME = re.compile(r"^NN_Grow/(linear|kd_tree|auto_scan)/(.+)/n:(\d+)$")
UNIT_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
ATOM = re.compile(r"^(R(\d+)|SO2|SO3|SE2|SE3)(\^(\d+))?$")
ATOM_SIZE = {"SO2": 1, "SO3": 4, "SE2": 3, "SE3": 7}
DISTANCE_STEPS = 6.0  # AutoIndex::kDistanceSteps


def state_size(spec):
    """Coordinates of a state of an NN_Grow space ("R16", "SE3^4", "R3xSO3")."""
    total = 0
    for part in spec.split("x"):
        m = ATOM.match(part)
        if not m:
            raise SystemExit(f"calibrate_auto: space '{spec}': cannot read '{part}' "
                             "(expected R<d>, SO2, SO3, SE2 or SE3, optionally ^k)")
        size = int(m.group(2)) if m.group(2) else ATOM_SIZE[m.group(1)]
        total += size * (int(m.group(4)) if m.group(4) else 1)
    return total


def has_so3(spec):
    return "SO3" in spec or "SE3" in spec


def bounds_first(spec):
    """Whether auto's scan bounds states first (scan_bounds_first() in
    nn/auto_index.hpp): a product with an SO(3) atom, or R^d alone."""
    return (has_so3(spec) and ("SE3" in spec or "x" in spec or "^" in spec)) or re.fullmatch(r"R\d+", spec) is not None


def growth_rows(bench):
    """{(spec, n): {backend: (median ns per step, dist_evals, nodes_visited)}}."""
    runs = {}
    for b in bench.get("benchmarks", []):
        if b.get("run_type") == "aggregate" or b.get("error_occurred"):
            continue
        m = NAME.match(b.get("run_name", b["name"]))
        if not m:
            continue
        backend, spec, n = m.group(1), m.group(2), int(m.group(3))
        ns = b["real_time"] * UNIT_NS[b.get("time_unit", "ns")] / n
        entry = runs.setdefault((spec, n), {}).setdefault(backend, {"ns": [], "evals": 0.0, "nodes": 0.0})
        entry["ns"].append(ns)
        entry["evals"] = float(b.get("dist_evals", 0.0))
        entry["nodes"] = float(b.get("nodes_visited", 0.0))
    return {key: {be: (statistics.median(v["ns"]), v["evals"], v["nodes"]) for be, v in per.items()}
            for key, per in runs.items()}


def price(spec, per):
    """(D ns, node cost, bound cost) of one (space, n); None where a row lacks
    what it needs."""
    if "linear" not in per or per["linear"][1] <= 0:
        return None, None, None
    size = state_size(spec)  # reads the spec: an unreadable one is an error
    lin_ns, lin_evals, _ = per["linear"]
    dist_ns = lin_ns / lin_evals
    node = bound = None
    if "kd_tree" in per and per["kd_tree"][2] > 0:
        kd_ns, kd_evals, kd_nodes = per["kd_tree"]
        node = max(0.0, kd_ns / dist_ns - kd_evals) / kd_nodes
        if has_so3(spec):  # box_node_cost is per (state size + 6) distance steps
            node *= size + DISTANCE_STEPS
    if "auto_scan" in per and bounds_first(spec):
        scan_ns, scan_evals, _ = per["auto_scan"]
        bound = max(0.0, scan_ns / dist_ns - scan_evals) / lin_evals
    return dist_ns, node, bound


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bench_json", help="Google Benchmark JSON with NN_Grow/linear, kd_tree and auto_scan rows")
    ap.add_argument("--min-n", type=int, default=300, help="the smallest growth priced (default 300)")
    args = ap.parse_args(argv)
    try:
        with open(args.bench_json) as f:
            bench = json.load(f)
    except (OSError, ValueError) as e:
        raise SystemExit(f"calibrate_auto: {args.bench_json}: {e}")
    rows = growth_rows(bench)
    if not rows:
        raise SystemExit(f"calibrate_auto: {args.bench_json}: no NN_Grow/linear, kd_tree or auto_scan rows")
    plane, box, bound, l2_bound = [], [], [], []
    print(f"{'space':10s} {'n':>6s} {'ns/dist':>8s} {'node cost':>10s} {'bound cost':>10s}")
    for spec, n in sorted(rows, key=lambda k: (k[0], k[1])):
        if n < args.min_n:
            continue
        dist_ns, node, bnd = price(spec, rows[(spec, n)])
        if dist_ns is None:
            print(f"{spec:10s} {n:6d}  skipped (needs the linear row and its dist_evals counter)")
            continue
        (box if has_so3(spec) else plane).extend([node] if node is not None else [])
        (bound if has_so3(spec) else l2_bound).extend([bnd] if bnd is not None else [])
        show = lambda v: f"{v:10.3g}" if v is not None else f"{'-':>10s}"
        print(f"{spec:10s} {n:6d} {dist_ns:8.2f} {show(node)} {show(bnd)}")
    fitted = {name: statistics.median(v) for name, v in
              (("plane_node_cost", plane), ("box_node_cost", box), ("bound_cost", bound),
               ("l2_bound_cost", l2_bound)) if v}
    if not fitted:
        print("calibrate_auto: no row could be priced", file=sys.stderr)
        return 1
    print()
    for name in ("plane_node_cost", "box_node_cost", "bound_cost", "l2_bound_cost"):
        if name not in fitted:
            print(f"{name}: no rows of its kind; keep the default")
    print(" ".join(f"--nn-option {k}={v:.3g}" for k, v in fitted.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
