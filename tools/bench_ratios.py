#!/usr/bin/python3
"""Speed ratios from one Google Benchmark JSON run of `bench`.

Every family name is Area/Variant/space/arg:value (CD and LP:
Area/scenario/Variant/arg:value); this groups the runs by (Area, space, args), takes each variant's median real time over the
repetitions of that run, and prints, for each group, every variant's time
and its speed-up over the peer (peer time / variant time). Use it only on
one run: ratios are only meaningful between runs on the same machine at the
same moment.

  tools/bench_ratios.py results/nn.json --peer ompl_gnat [--variants kd_tree,gnat]
  tools/bench_ratios.py results/nn.json --peer nanoflann --markdown
  tools/bench_ratios.py results/nn.json --peer ompl_gnat --best linear,kd_tree,gnat,cgal_kd
  tools/bench_ratios.py results/chi.json --peer ompl_PRMstar --variants sprm_star --counters chi,solved

With --best, each group shows only the fastest of the listed variants.
With --counters, each row also shows those counters' medians over the
repetitions, the variant's then the peer's (e.g. chi for the Chi family).
With --metric C, the ratios are of counter C, in seconds, instead of the
real time (e.g. nn_total_s, a Chi run's T_NN):

  tools/bench_ratios.py results/chi.json --peer sprm_star_per_vertex --variants sprm_star --metric nn_total_s
"""
import argparse
import json
import statistics
import sys
from collections import defaultdict


# Where the variant stands in a family name: Area/Variant/... by default,
# Area/<scenario>/<checker>/... for CD and LP.
VARIANT_FIELD = {"CD": 2, "LP": 2, "CDSetup": 2}


def load(path, counter_names=(), metric=None):
    runs = json.load(open(path))["benchmarks"]
    times = defaultdict(list)
    by_rep = defaultdict(dict)  # name -> repetition index -> time
    counters = defaultdict(lambda: defaultdict(list))
    units = {}
    for b in runs:
        if b.get("run_type") == "aggregate" or b.get("error_occurred"):
            continue
        name = b.get("run_name", b["name"])
        if metric is not None and metric not in b:
            continue
        value = b["real_time"] if metric is None else b[metric]
        times[name].append(value)
        by_rep[name][b.get("repetition_index", len(by_rep[name]))] = value
        units[name] = b.get("time_unit", "ns") if metric is None else "s"
        for c in counter_names:
            if c in b:
                counters[name][c].append(b[c])
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    medians = {n: statistics.median(t) * scale[units[n]] for n, t in times.items()}
    counter_medians = {n: {c: statistics.median(v) for c, v in cs.items()} for n, cs in counters.items()}
    reps = {n: {i: t * scale[units[n]] for i, t in r.items()} for n, r in by_rep.items()}
    return medians, reps, counter_medians


def spread(variant_reps, peer_reps):
    """The speed-up of each repetition against the peer's repetition of the
    same index (with --benchmark_enable_random_interleaving, the two ran at
    about the same moment): (min, max), or None without common indices."""
    common = sorted(set(variant_reps) & set(peer_reps))
    if not common:
        return None
    ratios = [peer_reps[i] / variant_reps[i] for i in common]
    return min(ratios), max(ratios)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("json")
    ap.add_argument("--peer", required=True, help="variant every other is compared with")
    ap.add_argument("--variants", default="", help="comma-separated variants to show (default: all)")
    ap.add_argument("--best", default="", help="comma-separated variants: show only the fastest per group")
    ap.add_argument("--counters", default="", help="comma-separated counters to show for variant and peer")
    ap.add_argument("--metric", default=None, help="a counter in seconds to compare instead of the real time")
    ap.add_argument("--markdown", action="store_true")
    args = ap.parse_args()
    counter_names = [c for c in args.counters.split(",") if c]
    median, reps, counters = load(args.json, counter_names, args.metric)
    groups = defaultdict(dict)
    for name, t in median.items():
        parts = name.split("/")
        if len(parts) < 3:
            continue
        at = VARIANT_FIELD.get(parts[0], 1)
        area, variant = parts[0], parts[at]
        rest = "/".join(parts[1:at] + parts[at + 1:])
        groups[(area, rest)][variant] = (t, reps[name], counters.get(name, {}))
    wanted = [v for v in args.variants.split(",") if v]
    best = [v for v in args.best.split(",") if v]
    rows = []
    for (area, rest), variants in sorted(groups.items()):
        if args.peer not in variants:
            continue
        peer_t, peer_r, peer_c = variants[args.peer]
        group = []
        for variant, (t, n, c) in sorted(variants.items()):
            if variant == args.peer or (wanted and variant not in wanted) or (best and variant not in best):
                continue
            shown = [(c.get(name), peer_c.get(name)) for name in counter_names]
            group.append((area, rest, variant, t, peer_t, peer_t / t, n, shown, spread(n, peer_r)))
        if best and group:
            group = [min(group, key=lambda row: row[3])]
        rows.extend(group)
    if not rows:
        sys.exit(f"no group has both the peer {args.peer!r} and another variant")
    if args.markdown:
        extra = "".join(f" {c} | {c} ({args.peer}) |" for c in counter_names)
        print(f"| benchmark | variant | time | {args.peer} | speed-up | per-rep range | reps |{extra}")
        print("|---|---|---|---|---|---|---|" + "---|---|" * len(counter_names))
        for area, rest, variant, t, pt, ratio, n, shown, sp in rows:
            cells = "".join(f" {num(v)} | {num(p)} |" for v, p in shown)
            print(f"| {area}/{rest} | {variant} | {fmt(t)} | {fmt(pt)} | {ratio:.2f}x | {span(sp)} | {len(n)} |{cells}")
    else:
        for area, rest, variant, t, pt, ratio, n, shown, sp in rows:
            cells = "".join(f"  {c} {num(v)} / {num(p)}" for c, (v, p) in zip(counter_names, shown))
            print(f"{area}/{rest:32s} {variant:12s} {fmt(t):>10s}  {args.peer} {fmt(pt):>10s}  x{ratio:6.2f} "
                  f"[{span(sp)}]  ({len(n)} reps){cells}")


def span(sp):
    """A per-repetition range; '!' flags one whose repetitions disagree on
    which side of 1 the ratio is, or spread over more than 25%."""
    if sp is None:
        return "-"
    low, high = sp
    flag = " !" if (low < 1.0 < high) or high > 1.25 * low else ""
    return f"{low:.2f}-{high:.2f}x{flag}"


def num(value):
    return "-" if value is None else f"{value:.3g}"


def fmt(seconds):
    for unit, s in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6), ("ns", 1e-9)):
        if seconds >= s:
            return f"{seconds / s:.3g} {unit}"
    return f"{seconds / 1e-9:.3g} ns"


if __name__ == "__main__":
    main()
