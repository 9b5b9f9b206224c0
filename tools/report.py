#!/usr/bin/python3
"""The study's report: results/runs.jsonl -> report.md + figures (PNG, SVG).

  tools/report.py --runs FILE [--radii FILE] [--bench FILE] [--nncd PATH] --out DIR

Every figure and table of the paper that tools/study.py reproduces, each point
the mean over seeds with the 20th and 80th percentiles as error bars (as the
paper's Sec. 4.1), and beside each one the paper's result and ours. The
agreement is decided by code from the data (rank correlations, ratios), so the
words stay true when the data change. Output is a pure function of the inputs:
no clock, SVGs with a fixed hash salt and no date.
"""

import argparse
import json
import math
import os
import subprocess
import sys
from dataclasses import dataclass, field

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
import numpy as np  # noqa: E402
from scipy import stats as sstats  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
plt.rcParams.update({"svg.hashsalt": "nncd-report", "figure.dpi": 100, "font.size": 9,
                     "axes.grid": True, "grid.alpha": 0.3, "legend.fontsize": 8})
DASH = "–"  # what a table prints for a value that does not exist


class ReportError(Exception):
    """Bad input: the message names the file and, where it applies, the line."""


# --- input --------------------------------------------------------------------

def read_json_lines(path):
    try:
        with open(path) as f:
            lines = f.readlines()
    except OSError as e:
        raise ReportError(f"{path}: cannot read: {e.strerror}")
    out = []
    for number, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            out.append((number, json.loads(line)))
        except json.JSONDecodeError as e:
            raise ReportError(f"{path}:{number}: not a JSON object: {e.msg} (column {e.colno})")
    if not out:
        raise ReportError(f"{path}: empty file (expected a study header and job lines)")
    return out


def load_runs(path):
    """(header, [record]) from a study runs file; records sorted by job index."""
    lines = read_json_lines(path)
    number, header = lines[0]
    if not isinstance(header, dict) or header.get("nncd_study") != 1:
        raise ReportError(f"{path}:{number}: expected the study header {{\"nncd_study\": 1, ...}} on the first line")
    records = []
    for number, rec in lines[1:]:
        job = rec.get("job") if isinstance(rec, dict) else None
        if not isinstance(job, dict) or not {"index", "experiment", "point", "seed"} <= job.keys():
            raise ReportError(f"{path}:{number}: expected a job record {{\"job\": {{index, experiment, point, "
                              f"seed, ...}}, \"result\" | \"error\"}}")
        if ("result" in rec) == ("error" in rec):
            raise ReportError(f"{path}:{number}: a job record has exactly one of \"result\" and \"error\"")
        if "result" in rec:
            for key in ("time_s", "counts", "chi"):
                if key not in rec["result"]:
                    raise ReportError(f"{path}:{number}: the result lacks \"{key}\"")
        records.append(rec)
    records.sort(key=lambda r: r["job"]["index"])
    return header, records


def load_json(path, kind):
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        raise ReportError(f"{path}: cannot read: {e.strerror}")
    except json.JSONDecodeError as e:
        raise ReportError(f"{path}:{e.lineno}: not valid JSON ({kind}): {e.msg}")


# --- aggregation --------------------------------------------------------------

@dataclass
class Stat:
    """Mean and the 20th / 80th percentiles (linear) of one quantity at one point."""
    mean: float
    lo: float
    hi: float
    n: int


def stat(values):
    v = np.array([x for x in values if x is not None and math.isfinite(x)], dtype=float)
    if v.size == 0:
        return None
    lo, hi = np.percentile(v, [20, 80])
    return Stat(float(v.mean()), float(lo), float(hi), int(v.size))


@dataclass
class Point:
    """One point of an experiment: its successful runs and its failed jobs."""
    point: dict
    runs: list = field(default_factory=list)  # results
    failed: list = field(default_factory=list)  # error messages

    def stat(self, metric):
        return stat([metric(r) for r in self.runs])

    def mean(self, metric, default=None):
        s = self.stat(metric)
        return s.mean if s else default

    @property
    def solved(self):
        return sum(1 for r in self.runs if r.get("solved"))


class Study:
    def __init__(self, header, records):
        self.header = header
        self.records = records
        self.points = {}  # experiment -> {point key: Point}, in job index order
        for rec in records:
            job = rec["job"]
            key = tuple(sorted(job["point"].items()))
            p = self.points.setdefault(job["experiment"], {}).setdefault(key, Point(job["point"]))
            if "result" in rec:
                p.runs.append(rec["result"])
            else:
                p.failed.append(str(rec["error"]))

    def of(self, experiment, **where):
        """The points of an experiment whose point matches `where`, with runs or failures."""
        return [p for p in self.points.get(experiment, {}).values()
                if all(p.point.get(k) == v for k, v in where.items())]

    def values(self, experiment, key):
        return sorted({p.point[key] for p in self.of(experiment) if key in p.point}, key=str_sort)

    def failures(self, experiment):
        return [m for p in self.of(experiment) for m in p.failed]


def str_sort(x):
    return (0, x, "") if isinstance(x, (int, float)) else (1, 0, str(x))


# The quantities of one run. T_NN = nearest + k-NN + R-NN (chi's numerator);
# T_CD = every CD call, inside LP or not (chi's denominator).
def t_nn(r):
    t = r["time_s"]
    return t["nn"] + t["knn"] + t["rnn"]


def chi(r):
    return r["chi"]


def total(r):
    return r["time_s"]["total"]


def count(name):
    return lambda r: r["counts"][name]


def cost(r):
    return r["cost"] if r.get("solved") else None


# Fig. 1 / Fig. 5: the total split into parts that add up to it (profile.hpp:
# other = total - NN - CD - graph - (LP - CD in LP)).
BREAKDOWN = [
    ("NN (nearest, k-NN, R-NN)", "#1f77b4", t_nn),
    ("CD outside LP", "#d62728", lambda r: r["time_s"]["cd"] - r["time_s"]["cd_in_lp"]),
    ("CD inside LP", "#ff9896", lambda r: r["time_s"]["cd_in_lp"]),
    ("LP's own work (interpolation)", "#ffbb78", lambda r: max(r["time_s"]["lp"] - r["time_s"]["cd_in_lp"], 0.0)),
    ("graph search", "#2ca02c", lambda r: r["time_s"]["graph"]),
    ("other", "#c7c7c7", lambda r: r["time_s"]["other"]),
]


# --- decisions from the data --------------------------------------------------

@dataclass
class Trend:
    rho: float
    pairs: int

    @property
    def word(self):
        if self.pairs < 3 or not math.isfinite(self.rho):
            return "shows no trend we can decide (too few or constant values)"
        if self.rho >= 0.5:
            return "rises"
        if self.rho <= -0.5:
            return "falls"
        return "shows no clear trend"

    @property
    def sign(self):
        return 0 if self.pairs < 3 or not math.isfinite(self.rho) or abs(self.rho) < 0.5 else (1 if self.rho > 0
                                                                                                  else -1)

    def __str__(self):
        rho = f"{self.rho:+.2f}" if math.isfinite(self.rho) else DASH
        return f"{self.word} (Spearman rho = {rho} over {self.pairs} runs)"


def trend(points, x, y):
    """Spearman rank correlation of y against x over every run of the points."""
    xs, ys = [], []
    for p in points:
        for r in p.runs:
            xv, yv = x(p, r), y(r)
            if xv is not None and yv is not None and math.isfinite(xv) and math.isfinite(yv):
                xs.append(xv)
                ys.append(yv)
    if len(xs) < 3 or len(set(xs)) < 2 or len(set(ys)) < 2:
        return Trend(float("nan"), len(xs))
    return Trend(float(sstats.spearmanr(xs, ys)[0]), len(xs))


def by_point(key):
    return lambda p, r: p.point[key]


def verdict(agree):
    return {True: "**Agrees.**", False: "**Differs.**", None: "**Undecided** (not enough data)."}[agree]


def agree_sign(tr, expected):
    return None if tr.sign == 0 and tr.pairs < 3 else tr.sign == expected


# --- formatting ---------------------------------------------------------------

def fmt(x, digits=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return DASH
    if isinstance(x, int) or (abs(x) >= 100 and float(x).is_integer()):
        return f"{int(x):,}"
    if abs(x) >= 10 ** digits:
        return f"{x:,.0f}"
    return f"{x:.{digits}g}"


def fmt_int(x):
    return DASH if x is None or not math.isfinite(x) else f"{x:,.0f}"


def fmt_count(x):
    """Counts as the paper prints them: 4.2K, 1,105K."""
    if x is None or not math.isfinite(x):
        return DASH
    if x < 1000:
        return f"{x:.0f}"
    return f"{x / 1000:.1f}K" if x < 1e5 else f"{x / 1000:,.0f}K"


def fmt_stat(s, digits=3):
    return DASH if s is None else f"{fmt(s.mean, digits)} [{fmt(s.lo, digits)}, {fmt(s.hi, digits)}]"


def fmt_seconds(x):
    return DASH if x is None else (f"{x * 1e3:.3g} ms" if x < 1 else f"{x:.3g} s")


def table(headers, rows):
    out = ["| " + " | ".join(headers) + " |", "|" + "|".join("---" for _ in headers) + "|"]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out)


def solved_cell(p):
    runs = len(p.runs) + len(p.failed)
    return f"{p.solved}/{runs}" + (f" ({len(p.failed)} failed)" if p.failed else "")


# --- plots --------------------------------------------------------------------

class Figures:
    """Writes each figure as PNG and SVG under DIR/figures; returns the Markdown."""

    def __init__(self, out_dir):
        self.out_dir = out_dir
        os.makedirs(os.path.join(out_dir, "figures"), exist_ok=True)
        self.written = []

    def save(self, fig, name, alt):
        for ext, meta in (("png", {"Software": None}), ("svg", {"Date": None, "Creator": None})):
            fig.savefig(os.path.join(self.out_dir, "figures", f"{name}.{ext}"), format=ext, metadata=meta,
                        bbox_inches="tight")
        plt.close(fig)
        self.written.append(name)
        return f"![{alt}](figures/{name}.png) ([SVG](figures/{name}.svg))"


def axes(ncols=1, width=5.0, height=3.4):
    fig, ax = plt.subplots(1, ncols, figsize=(width * ncols, height), squeeze=False, layout="constrained")
    return fig, list(ax[0])


def no_data(ax, why):
    ax.text(0.5, 0.5, why, ha="center", va="center", transform=ax.transAxes, wrap=True)
    ax.set_xticks([])
    ax.set_yticks([])


def errorbar(ax, xs, ss, label, marker="o", **kw):
    """Means with 20th-80th percentile bars; points without data are skipped."""
    keep = [(x, s) for x, s in zip(xs, ss) if x is not None and s is not None]
    if not keep:
        return False
    x = [k[0] for k in keep]
    m = np.array([k[1].mean for k in keep])
    err = np.array([[max(m[i] - k[1].lo, 0.0) for i, k in enumerate(keep)],
                    [max(k[1].hi - m[i], 0.0) for i, k in enumerate(keep)]])
    ax.errorbar(x, m, yerr=err, marker=marker, capsize=3, label=label, **kw)
    return True


def log_if_spans_decades(ax, values, decades=1.5):
    v = [x for x in values if x is not None and x > 0]
    if len(v) >= 2 and math.log10(max(v) / min(v)) >= decades:
        ax.set_yscale("log")


def chi_plot(figures, name, title, xlabel, series, failed_note=""):
    """chi against x, one curve per series: [(label, [(x, Point)])]."""
    fig, (ax,) = axes()
    drawn, values = False, []
    for label, xp in series:
        ss = [p.stat(chi) for _, p in xp]
        drawn |= errorbar(ax, [x for x, _ in xp], ss, label)
        values += [s.hi for s in ss if s] + [s.lo for s in ss if s]
    if drawn:
        log_if_spans_decades(ax, values)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(r"$\chi$ = T$_{NN}$ / T$_{CD}$")
        if len(series) > 1:
            ax.legend()
    else:
        no_data(ax, "no successful runs" + failed_note)
    ax.set_title(title)
    return figures.save(fig, name, title)


def breakdown_plot(figures, name, title, xlabel, xp):
    """Stacked time per primitive, in seconds and as a share of the total: [(x label, Point)]."""
    fig, (ax_s, ax_f) = axes(2)
    pts = [(x, p) for x, p in xp if p.runs]
    if not pts:
        for ax in (ax_s, ax_f):
            no_data(ax, "no successful runs")
    else:
        idx = np.arange(len(pts))
        means = np.array([[p.mean(f, 0.0) for _, _, f in BREAKDOWN] for _, p in pts])
        totals = means.sum(axis=1)
        shares = means / np.where(totals > 0, totals, 1.0)[:, None]
        for ax, data, ylabel in ((ax_s, means, "seconds (mean over runs)"), (ax_f, shares * 100, "% of total")):
            bottom = np.zeros(len(pts))
            for j, (label, colour, _) in enumerate(BREAKDOWN):
                ax.bar(idx, data[:, j], bottom=bottom, color=colour, label=label, width=0.7)
                bottom += data[:, j]
            ax.set_xticks(idx, [str(x) for x, _ in pts])
            ax.set_xlabel(xlabel)
            ax.set_ylabel(ylabel)
        ax_f.legend(loc="center left", bbox_to_anchor=(1.0, 0.5))
    fig.suptitle(title)
    return figures.save(fig, name, title)


def nn_share(p):
    """NN's share of the summed breakdown at a point (mean times)."""
    parts = [p.mean(f, 0.0) for _, _, f in BREAKDOWN]
    return parts[0] / sum(parts) if sum(parts) > 0 else None


def cd_share(p):
    parts = [p.mean(f, 0.0) for _, _, f in BREAKDOWN]
    return (parts[1] + parts[2]) / sum(parts) if sum(parts) > 0 else None


# --- the report's sections ----------------------------------------------------

@dataclass
class Section:
    anchor: str
    title: str
    body: list

    def markdown(self):
        return f'<a id="{self.anchor}"></a>\n## {self.title}\n\n' + "\n\n".join(self.body)


def finish(study, experiment, anchor, title, body):
    """The section; when the runs file has no job of the experiment, its figures stay (empty) and the
    comparison with the paper says so instead of judging nothing."""
    body = [b for b in body if b]
    if not study.of(experiment):
        body = [b for b in body if not b.startswith("**Paper vs nncd")]
        body.insert(0, f"This runs file has no job of experiment `{experiment}` (the study ran without it), so "
                       "there is nothing to compare with the paper here.")
    return Section(anchor, title, body)


def failure_note(study, experiment):
    fails = study.failures(experiment)
    if not fails:
        return None
    common = max(set(fails), key=lambda m: (fails.count(m), m))
    return (f"**{len(fails)} failed job(s)** in this experiment (not in the means); "
            f"the most common error: `{common}`.")


def counts_row(p, names):
    return [fmt_count(p.mean(count(c))) for c in names]


def paper_table(caption, headers, rows):
    return f"*{caption}*\n\n" + table(headers, rows)


def new_state_check(points):
    """How the runs' rrt_star checked the state it steered to ("in-motion",
    OMPL's order, or "separate"); runs from before the option were separate."""
    orders = {r.get("new_state_check", "separate") for p in points for r in p.runs}
    return orders.pop() if len(orders) == 1 else "mixed"


def lpa_order_note(points):
    """Why #LP-A is or is not N, from the runs' own order."""
    order = new_state_check(points)
    if order == "in-motion":
        return ("our rrt_star checks the new state inside LP-A, as OMPL's DiscreteMotionValidator does inside "
                "checkMotion, so every iteration that steered is an LP-A call")
    return ("these runs checked the new state by CD outside LP (`--new-state-check separate`) and called LP-A "
            "only when it was valid, whereas OMPL's DiscreteMotionValidator checks it inside checkMotion")


def mean_vertices(p):
    return p.mean(lambda r: r["vertices"])


def section_mplb(study, figures):
    exp = "mplb_grid3d"
    pts = sorted(study.of(exp), key=lambda p: p.point["samples"])
    body = [failure_note(study, exp)]
    xp = [(f"{fmt_int(mean_vertices(p))}", p) for p in pts]
    body.append("### Fig. 1: time breakdown of MPLB on grid3d\n\n" +
                breakdown_plot(figures, "fig1_mplb_breakdown", "Fig. 1: MPLB on grid3d, time per primitive",
                               "n (valid samples, mean)", xp))
    body.append("### Fig. 3: chi of MPLB against n\n\n" +
                chi_plot(figures, "fig3_mplb_chi", "Fig. 3: MPLB on grid3d, chi against n",
                         "n (valid samples, mean vertices)", [("MPLB", [(mean_vertices(p), p) for p in pts])]))
    names = ["rnn", "cd", "lp", "cd_in_lp"]
    rows = [[fmt_int(mean_vertices(p)), f"{p.point['samples']:,}", *counts_row(p, names), fmt_stat(p.stat(chi)),
             solved_cell(p)] for p in pts]
    body.append("### Table 2: operation counts of MPLB (means)\n\n" +
                table(["n (vertices)", "samples drawn", "#R-NN", "#CD", "#LP", "#CD in LP", "chi [p20, p80]",
                       "solved/runs"], rows))
    body.append(paper_table("Paper, Table 2 (OMPL 1.1, 50 runs)", ["n", "#R-NN", "#CD", "#LP", "#CD in LP"],
                            [["1,600", "3.1K", "4.2K", "9.5K", "159K"], ["3,200", "6.3K", "8.5K", "20.8K", "308K"],
                             ["6,400", "12.7K", "16.9K", "44.2K", "598K"],
                             ["12,800", "25.5K", "33.9K", "86.7K", "1,105K"]]))
    ok = [p for p in pts if p.runs]
    if ok:
        tr = trend(ok, lambda p, r: r["vertices"], chi)
        share_tr = trend(ok, lambda p, r: r["vertices"], lambda r: t_nn(r) / total(r) if total(r) > 0 else None)
        last = ok[-1]
        valid = np.mean([r["vertices"] / p.point["samples"] for p in ok for r in p.runs])
        chi_last = last.mean(chi)
        body.append(
            "**Paper vs nncd (Fig. 1).** The paper: \"with several thousands of iterations, which are required for "
            "obtaining a high-quality solution, NN dominates the running time of the algorithm\". "
            f"Ours: NN's share of the total {share_tr}; at the largest point (n = {fmt_int(mean_vertices(last))} "
            f"valid samples) NN takes {fmt(100 * nn_share(last), 2)}% of the run against CD's "
            f"{fmt(100 * cd_share(last), 2)}%. "
            f"{verdict(None if share_tr.pairs < 3 else share_tr.sign == 1 and nn_share(last) > cd_share(last))} "
            f"Why the sizes differ: our grid3d's free space is small, {fmt(100 * valid, 2)}% of the samples drawn "
            "are valid, so the study draws about ten times n samples and the CD of invalid samples weighs more "
            "than in the paper; our largest quick-mode n is below the paper's 12,800.")
        body.append(
            "**Paper vs nncd (Fig. 3, Table 2).** The paper: chi of MPLB grows with the number n of valid samples "
            "(Fig. 3), and its operation counts grow linearly with n (Table 2). "
            f"Ours: chi {tr}; at the largest point chi = {fmt(chi_last)}, so NN takes "
            f"{'more' if chi_last > 1 else 'less'} time than CD there. {verdict(agree_sign(tr, 1))} "
            f"Why the counts differ: the paper's #CD is about 2.6 n, ours about {fmt(1 / valid if valid else None, 2)} "
            f"n (the small free space); MPLB solved {sum(p.solved for p in ok)} of {sum(len(p.runs) for p in ok)} "
            "runs at these n, and its #LP and #CD in LP stay far below the paper's (Table 2 above), which leaves "
            "CD to the samples' checks. nncd's CD and kd-tree are both faster than OMPL 1.1 + FCL of 2016, so "
            "absolute chi is not comparable, only its trend.")
    return finish(study, exp, "fig1", "Fig. 1, Fig. 3, Table 2: MPLB on grid3d against n", body)


# The two scenes of Figs. 4-5: our cubicles (furnished: partitions, beams,
# desks) and its open rooms (walls and doorways only), closer to OMPL.app's.
RRT_D_SCENES = [
    ("rrt_star_cubicles_d", "fig4", "", "cubicles"),
    ("rrt_star_cubicles_open_d", "fig4open", "_open", "cubicles:furniture=0 (walls and doorways only)"),
]


def section_rrt_d(study, figures, exp, anchor, suffix, scene):
    ns = study.values(exp, "N")
    body = [failure_note(study, exp)]
    series = [(f"N = {n:,}", [(p.point["d"], p) for p in sorted(study.of(exp, N=n),
                                                                  key=lambda p: p.point["d"])]) for n in ns]
    body.append(f"### Fig. 4: chi of RRT* on {scene} against d\n\n" +
                chi_plot(figures, f"fig4_rrt_star_chi_d{suffix}", f"Fig. 4: RRT* on {scene}, chi against d (d = 6 l)",
                         "d (C-space dimension)", series))
    big = ns[-1] if ns else None
    at_big = sorted(study.of(exp, N=big), key=lambda p: p.point["d"]) if big else []
    body.append(f"### Fig. 5: time breakdown of RRT* on {scene} against d (N = {fmt(big)})\n\n" +
                breakdown_plot(figures, f"fig5_rrt_star_breakdown_d{suffix}",
                               f"Fig. 5: RRT* on {scene}, time per primitive, N = {fmt(big)}", "d",
                               [(p.point["d"], p) for p in at_big]))
    names = ["nn", "rnn", "cd", "lp_a", "lp_b", "cd_in_lp"]
    rows = [[p.point["d"], p.point["robots"], *counts_row(p, names), fmt_int(mean_vertices(p)), fmt_stat(p.stat(chi)),
             solved_cell(p)] for p in at_big]
    body.append(f"### Table 3: operation counts of RRT* on {scene} (means, N = {fmt(big)})\n\n" +
                table(["d", "robots", "#NN", "#R-NN", "#CD", "#LP-A", "#LP-B", "#CD in LP", "vertices",
                       "chi [p20, p80]", "solved/runs"], rows))
    body.append(paper_table("Paper, Table 3 (N = 80K)", ["d", "#NN", "#R-NN", "#CD", "#LP-A", "#LP-B", "#CD in LP"],
                            [["12", "80K", "10.2K", "80K", "80K", "325K", "4,235K"],
                             ["24", "80K", "7.5K", "80K", "80K", "724K", "4,135K"],
                             ["36", "80K", "5.7K", "80K", "80K", "886K", "3,812K"]]))
    ok = [p for p in at_big if p.runs]
    if ok:
        per_n = []
        slopes = []
        for n in ns:
            pts = [p for p in study.of(exp, N=n) if p.runs]
            per_n.append(f"N = {n:,}: chi {trend(pts, by_point('d'), chi)}")
            xy = [(p.point["d"], p.mean(chi)) for p in pts]
            if len(xy) >= 2:
                slopes.append(np.polyfit([a for a, _ in xy], [b for _, b in xy], 1)[0])
        tr_big = trend(ok, by_point("d"), chi)
        share_tr = trend(ok, by_point("d"), lambda r: t_nn(r) / total(r) if total(r) > 0 else None)
        slope_up = len(slopes) >= 2 and all(b > a for a, b in zip(slopes, slopes[1:]))
        lpa_share = np.mean([r["counts"]["lp_a"] / p.point["N"] for p in ok for r in p.runs])
        # How big the tree gets at each d decides which explanation the data support.
        sizes = ", ".join(f"{fmt_int(mean_vertices(p))} at d = {p.point['d']}" for p in ok)
        stuck = mean_vertices(ok[-1]) < 0.01 * big
        why_tree = (f"Why: the tree's size after {fmt(big)} iterations (mean vertices: {sizes}). "
                    + ("At the largest d RRT* almost never extends (a step moves every robot at once, each "
                       "towards a random place anywhere on the floor, and every robot's motion must be free; the "
                       "chance of that falls geometrically with l), so each NN query searches a "
                       "tiny tree and stays cheap while every iteration still pays a CD call, which keeps chi low "
                       "there. " if stuck else
                       "The tree grows at every d, so NN queries search a real tree. "))
        body.append(
            f"**Paper vs nncd (Fig. 4, Table 3, {scene}).** The paper: as d grows the number of unsuccessful "
            "iterations grows, which \"induces a linear increase in chi for a given N\", and \"the slope of this "
            f"line increases with N\". Ours: {'; '.join(per_n)}. The fitted slope "
            f"{'increases' if slope_up else 'does not increase'} with N "
            f"({', '.join(fmt(s) for s in slopes) or DASH} per dimension). "
            f"{verdict(None if tr_big.pairs < 3 else tr_big.sign == 1 and slope_up)} " + why_tree +
            f"Our #LP-A is {fmt(100 * lpa_share, 2)}% of N where the paper's equals N: {lpa_order_note(ok)}. "
            "nncd's CD and kd-tree are both faster than OMPL 1.1 + FCL, so the absolute chi differs too.")
        body.append(
            f"**Paper vs nncd (Fig. 5, {scene}).** The paper: at N = 80K, \"as d grows most of the time is spent on "
            f"NN calls due to the increase in the portion of unsuccessful iterations\". Ours, at N = {fmt(big)}: NN's "
            f"share of the total {share_tr}, {fmt(100 * nn_share(ok[0]), 2)}% at d = {ok[0].point['d']} and "
            f"{fmt(100 * nn_share(ok[-1]), 2)}% at d = {ok[-1].point['d']}; CD takes {fmt(100 * cd_share(ok[-1]), 2)}% "
            f"there. {verdict(None if share_tr.pairs < 3 else share_tr.sign == 1 and nn_share(ok[-1]) > 0.5)}" +
            (" Why: unsuccessful iterations cost a CD call each but, with the tree this small, almost no NN time."
             if stuck else ""))
    return finish(study, exp, anchor, f"Figs. 4, 5, Table 3: RRT* on {scene} against d", body)


def section_hypercube(study, figures):
    exp = "sprm_star_hypercube"
    mus = study.values(exp, "mu")
    body = [failure_note(study, exp)]
    curves = {}
    for connect, tag, name in (("rnn", "a", "R-NN"), ("knn", "b", "K-NN")):
        series = [(f"mu = {mu:g}", [(p.point["d"], p) for p in sorted(study.of(exp, connect=connect, mu=mu),
                                                                       key=lambda p: p.point["d"])]) for mu in mus]
        curves[connect] = series
        n = next((p.point["n"] for _, xp in series for _, p in xp), None)
        body.append(f"### Fig. 6{tag}: sPRM* on the hypercube with {name}, n = {fmt(n)}\n\n" +
                    chi_plot(figures, f"fig6{tag}_sprm_star_{connect}",
                             f"Fig. 6{tag}: sPRM* on the d-hypercube, {name}, n = {fmt(n)}", "d", series))
    ds = study.values(exp, "d")
    rows = []
    for d in ds:
        row = [d]
        for connect in ("rnn", "knn"):
            for mu in mus:
                p = next(iter(study.of(exp, connect=connect, mu=mu, d=d)), None)
                row.append(fmt_stat(p.stat(chi)) if p else DASH)
        rows.append(row)
    heads = ["d"] + [f"chi {c}, mu={mu:g}" for c in ("R-NN", "K-NN") for mu in mus]
    body.append("### Table (Fig. 6a, 6b): chi [p20, p80] of sPRM* against d\n\n" + table(heads, rows))
    count_rows = []
    for connect in ("rnn", "knn"):
        for mu in mus:
            for p in sorted(study.of(exp, connect=connect, mu=mu), key=lambda p: p.point["d"]):
                neighbours = p.mean(lambda r: r["edges"] / max(r["vertices"], 1))
                count_rows.append([connect, f"{mu:g}", p.point["d"], fmt_int(mean_vertices(p)),
                                   *counts_row(p, ["rnn", "knn", "cd", "lp", "cd_in_lp"]), fmt(neighbours),
                                   solved_cell(p)])
    body.append("<details><summary>Operation counts (means)</summary>\n\n" +
                table(["connect", "mu", "d", "vertices", "#R-NN", "#K-NN", "#CD", "#LP", "#CD in LP",
                       "edges per vertex", "solved/runs"], count_rows) + "\n\n</details>")
    words = []
    peaks = {}
    for label, xp in curves["rnn"]:
        xy = [(x, p.mean(chi)) for x, p in xp if p.runs]
        if len(xy) >= 3:
            d_peak = max(xy, key=lambda t: t[1])[0]
            peaks[label] = (d_peak, max(b for _, b in xy), d_peak not in (xy[0][0], xy[-1][0]))
            words.append(f"{label}: peak chi {fmt(peaks[label][1])} at d = {d_peak}"
                         f" ({'inside the range' if peaks[label][2] else 'at an end of the range'})")
    if len(peaks) >= 2:
        tops = [v[1] for v in peaks.values()]
        locs = [v[0] for v in peaks.values()]
        rises = all(b > a for a, b in zip(tops, tops[1:]))
        moves = all(b >= a for a, b in zip(locs, locs[1:])) and locs[-1] > locs[0]
        words.append(f"the peak value {'rises' if rises else 'does not rise'} with mu and its d "
                     f"{'moves up' if moves else 'does not move up'}")
    rnn_agree = None
    if peaks:
        interior = sum(v[2] for v in peaks.values())
        rnn_agree = interior >= (len(peaks) + 1) // 2
    knn_trends = [(label, trend([p for _, p in xp if p.runs], by_point("d"), chi)) for label, xp in curves["knn"]]
    higher = []
    for (label, kxp), (_, rxp) in zip(curves["knn"], curves["rnn"]):
        r_at = {x: p.mean(chi) for x, p in rxp if p.runs}
        pairs = [(p.mean(chi), r_at[x]) for x, p in kxp if p.runs and x in r_at]
        if pairs:
            higher.append(sum(k > r for k, r in pairs) / len(pairs))
    knn_agree = None if not knn_trends or all(t.pairs < 3 for _, t in knn_trends) else \
        sum(t.sign == 1 for _, t in knn_trends) > len(knn_trends) / 2
    body.append(
        "**Paper vs nncd (Fig. 6a).** The paper expects and sees \"an initial increase of chi followed by a "
        "convergence to a constant value\", the peak at a larger d and higher for larger mu. "
        f"Ours, R-NN: {'; '.join(words) or DASH}. {verdict(rnn_agree)} "
        f"What moves chi, from the smallest to the largest d: {growth(curves['rnn'])}. The quick study's n and "
        "d range are smaller than the paper's (n = 5000, d up to 32 in the full study); nncd's CD on the "
        "hypercube is an O(d) box test and its kd-tree is faster than OMPL 1.1's structures, so absolute chi "
        "differs.")
    body.append(
        "**Paper vs nncd (Fig. 6b).** The paper: with K-NN, \"a growth in the ratio as a function of d by 2000%\", "
        "since k_n is smaller than the R-NN neighbour count by a factor of 2^d. "
        f"Ours, K-NN: {'; '.join(f'{label}: chi {t}' for label, t in knn_trends) or DASH}; K-NN's chi exceeds "
        f"R-NN's at {fmt(100 * float(np.mean(higher)) if higher else None, 2)}% of the (mu, d) points. "
        f"{verdict(knn_agree)} From the smallest to the largest d: {growth(curves['knn'])}.")
    return finish(study, exp, "fig6", "Fig. 6a, 6b: sPRM* on the hypercube against d", body)


def growth(series):
    """How T_NN, T_CD and the neighbours per vertex change between a curve's first and last point."""
    words = []
    for label, xp in series:
        xp = [(x, p) for x, p in xp if p.runs]
        if len(xp) < 2:
            continue
        (x0, a), (x1, b) = xp[0], xp[-1]
        ratio = [b.mean(f) / a.mean(f) if a.mean(f) else None for f in (t_nn, count("cd_in_lp"))]
        cd = b.mean(lambda r: r["time_s"]["cd"]) / a.mean(lambda r: r["time_s"]["cd"]) \
            if a.mean(lambda r: r["time_s"]["cd"]) else None
        epv = [p.mean(lambda r: r["edges"] / max(r["vertices"], 1)) for p in (a, b)]
        words.append(f"{label} (d = {x0} to {x1}): T_NN x{fmt(ratio[0], 3)}, T_CD x{fmt(cd, 3)} (#CD in LP "
                     f"x{fmt(ratio[1], 3)}), edges per vertex {fmt(epv[0], 3)} to {fmt(epv[1], 3)}")
    return "; ".join(words) or DASH


def scene_m(nncd, scenario, cache):
    """Obstacle complexity m of a scenario, from `nncd scene` (None if unavailable)."""
    if scenario in cache:
        return cache[scenario]
    m = None
    if nncd and os.access(nncd, os.X_OK):
        try:
            proc = subprocess.run([nncd, "scene", "--scenario", scenario, "--out", os.devnull], capture_output=True,
                                  text=True, timeout=60)
            m = json.loads(proc.stdout).get("m") if proc.returncode == 0 else None
        except (OSError, subprocess.TimeoutExpired, json.JSONDecodeError):
            m = None
    cache[scenario] = m
    return m


def section_lbt(study, figures, nncd):
    exp = "lbt_rrt_polygons"
    body = [failure_note(study, exp)]
    cache = {}

    def m_of(p):
        scenario = f"random_polygons:robots=8,polygons={p.point['polygons']},seed={p.point['sequence']}"
        return scene_m(nncd, scenario, cache)

    pts_all = study.of(exp)
    use_m = all(m_of(p) is not None for p in pts_all) and bool(pts_all)
    x_of = m_of if use_m else (lambda p: p.point["polygons"])
    xlabel = "m (obstacle complexity)" if use_m else "polygons (m unavailable: no nncd binary)"
    series = []
    for seq in study.values(exp, "sequence"):
        pts = sorted(study.of(exp, sequence=seq), key=lambda p: p.point["polygons"])
        series.append((f"sequence {seq}", [(x_of(p), p) for p in pts]))
    n = next((p.point["N"] for p in pts_all), None)
    body.append("### Fig. 7: chi of LBT-RRT against m\n\n" +
                chi_plot(figures, "fig7_lbt_rrt_chi_m", f"Fig. 7: LBT-RRT, 8 robots, N = {fmt(n)}: chi against m",
                         xlabel, series))
    names = ["nn", "rnn", "cd", "lp", "cd_in_lp"]
    rows = [[seq.split()[-1], p.point["polygons"], fmt(m_of(p)), *counts_row(p, names), fmt_int(mean_vertices(p)),
             fmt_stat(p.stat(chi)), solved_cell(p)] for seq, xp in series for _, p in xp]
    body.append("### Table 4: operation counts of LBT-RRT (means)\n\n" +
                table(["sequence", "polygons", "m", "#NN", "#R-NN", "#CD", "#LP", "#CD in LP", "vertices",
                       "chi [p20, p80]", "solved/runs"], rows))
    body.append(paper_table("Paper, Table 4 (N = 4K)", ["m", "#NN", "#R-NN", "#CD", "#LP", "#CD in LP"],
                            [["266", "4K", "2.5K", "4K", "8.1K", "496K"], ["704", "4K", "1.7K", "4K", "7.7K", "352K"],
                             ["1,262", "4K", "0.99K", "4K", "24.5K", "271K"],
                             ["1,476", "4K", "0.7K", "4K", "28.7K", "232K"]]))
    ok = [p for p in pts_all if p.runs]
    if ok:
        x = (lambda p, r: m_of(p)) if use_m else by_point("polygons")
        per_seq = [f"{label}: chi {trend([p for _, p in xp if p.runs], lambda p, r: x(p, r), chi)}"
                   for label, xp in series]
        tr = trend(ok, x, chi)
        lp_tr = trend(ok, x, count("lp"))
        rnn_tr = trend(ok, x, count("rnn"))
        cdlp_tr = trend(ok, x, count("cd_in_lp"))
        empty = [p for p in ok if p.point["polygons"] == 0]
        dense = max(ok, key=lambda p: p.point["polygons"])
        body.append(
            "**Paper vs nncd (Fig. 7, Table 4).** The paper: \"the ratio in both sets of environments decays "
            "polynomially as m grows\"; the LP count rises with m, CD inside LP and R-NN calls fall. "
            f"Ours: {'; '.join(per_seq)}. {verdict(agree_sign(tr, -1))} Counts against m: #LP {lp_tr.word}, "
            f"#CD in LP {cdlp_tr.word}, #R-NN {rnn_tr.word} (the paper: rises, falls, falls). "
            f"Why: our random_polygons scene is more cluttered per robot than OMPL.app's, so with 8 robots the tree "
            f"grows from {fmt(mean_vertices(empty[0]) if empty else None)} vertices in the empty scene to "
            f"{fmt(mean_vertices(dense))} with {dense.point['polygons']} polygons: R-NN calls (one per extension) "
            f"and rewiring LPs shrink with it, which is why #LP {lp_tr.word.split(' (')[0]} here where the "
            "paper's rises "
            "(there, few obstacles mean little rewiring; here, few obstacles mean a large tree). nncd's CD is "
            "several times faster than OMPL 1.1 + FCL, so the absolute chi differs.")
    return finish(study, exp, "fig7", "Fig. 7, Table 4: LBT-RRT on random_polygons against m", body)


def section_res(study, figures):
    exp = "rrt_star_cubicles_res"
    pts = sorted(study.of(exp), key=lambda p: p.point["res"])
    body = [failure_note(study, exp)]
    note = f" ({len(study.failures(exp))} failed jobs)" if study.failures(exp) else ""
    body.append("### Fig. 8: chi of RRT* against RES\n\n" +
                chi_plot(figures, "fig8_rrt_star_chi_res", "Fig. 8: RRT* on cubicles, chi against RES (inflated robot)",
                         "RES (fraction of the space's extent)", [("RRT*", [(p.point["res"], p) for p in pts])], note))
    names = ["nn", "rnn", "cd", "lp", "cd_in_lp"]
    rows = [[p.point["res"], *counts_row(p, names), fmt(p.mean(lambda r: r.get("margin"))), fmt_stat(p.stat(chi)),
             solved_cell(p)] for p in pts]
    body.append("### Table 5: operation counts of RRT* against RES (means)\n\n" +
                table(["RES", "#NN", "#R-NN", "#CD", "#LP", "#CD in LP", "inflation margin", "chi [p20, p80]",
                       "solved/runs"], rows))
    body.append(paper_table("Paper, Table 5 (N = 25K)", ["RES", "#NN", "#R-NN", "#CD", "#LP", "#CD in LP"],
                            [["0.01", "25K", "2.9K", "25K", "36.1K", "715K"],
                             ["0.02", "25K", "3K", "25K", "36.5K", "384K"],
                             ["0.04", "25K", "3K", "25K", "36.4K", "197K"]]))
    ok = [p for p in pts if p.runs]
    if len(ok) >= 2:
        tr = trend(ok, by_point("res"), chi)
        xy = [(p.point["res"], p.mean(chi)) for p in ok]
        pearson = float(np.corrcoef([a for a, _ in xy], [b for _, b in xy])[0, 1]) if len(xy) >= 3 else float("nan")
        halving = [b.mean(count("cd_in_lp")) / a.mean(count("cd_in_lp")) for a, b in zip(ok, ok[1:])
                   if a.mean(count("cd_in_lp"))]
        body.append(
            "**Paper vs nncd (Fig. 8, Table 5).** The paper: \"there is a linear correlation between RES and chi\"; "
            "when RES doubles, CD inside LP roughly halves; at OMPL's default 1% CD takes about twenty times NN's "
            "time, with a coarser RES and the inflated robot less than three times. "
            f"Ours: chi {tr}, Pearson r of the means = {fmt(pearson, 2)}; #CD in LP changes by "
            f"{', '.join('x' + fmt(h, 2) for h in halving) or DASH} per step of RES; at RES = {ok[0].point['res']} "
            f"CD takes {fmt(1 / ok[0].mean(chi) if ok[0].mean(chi) else None, 2)} times NN's time, at RES = "
            f"{ok[-1].point['res']} {fmt(1 / ok[-1].mean(chi) if ok[-1].mean(chi) else None, 2)} times. "
            f"{verdict(agree_sign(tr, 1))} "
            + ("Our #LP-A is about N (the new state is checked inside LP-A, as OMPL); "
               if new_state_check(ok) == "in-motion" else
               "Our #LP-A is below N (LP-A only after a valid new state, `--new-state-check separate`); ")
            + "the tree on cubicles is smaller than OMPL.app's, so our #CD in LP is lower than the paper's at every "
            "RES.")
    else:
        body.append("**Paper vs nncd (Fig. 8, Table 5).** The paper: \"there is a linear correlation between RES "
                    f"and chi\". Ours: successful runs at {len(ok)} RES value(s), too few to compare (the failures "
                    "are counted above"
                    + ("; the binary the study ran predates `nncd plan --inflate`" if any("--inflate" in m for m in
                                                                                         study.failures(exp)) else "")
                    + ").")
    return finish(study, exp, "fig8", "Fig. 8, Table 5: RRT* on cubicles against RES", body)


# (connect, label, marker, line style): R-NN with and without the heuristic often coincide, so they must
# stay distinguishable when one hides the other.
SCHEMES = [("rnn-heuristic", "R-NN with the heuristic", "o", "-"), ("rnn", "R-NN without it", "x", "--"),
           ("knn", "K-NN", "s", "-")]


def cost_curve(study, exp, scenario, connect):
    """[(time Stat, cost Stat | None, Point)] along n, for one connection scheme."""
    pts = sorted(study.of(exp, scenario=scenario, connect=connect), key=lambda p: p.point["n"])
    return [(p.stat(total), p.stat(cost), p) for p in pts if p.runs]


def reach_time(curve, level, min_success=0.5):
    """First time along the curve when the mean cost is at most the level, interpolated linearly in time
    from the previous point; points solved in fewer than half their runs do not count."""
    prev = None
    for t, c, p in curve:
        if c is None or p.solved < min_success * len(p.runs):
            continue
        if c.mean <= level:
            if prev is None or prev[1] <= c.mean:
                return t.mean
            t0, c0 = prev
            return t0 + (t.mean - t0) * (c0 - level) / (c0 - c.mean)
        prev = (t.mean, c.mean)
    return None


def section_lazy(study, figures):
    exp = "lazy_sprm_star_cost"
    scenarios = study.values(exp, "scenario")
    body = [failure_note(study, exp)]
    fig, axs = axes(max(len(scenarios), 1))
    reach_rows, summaries, tables = [], [], []
    for ax, scenario in zip(axs, scenarios or [None]):
        if scenario is None:
            no_data(ax, "no runs")
            continue
        curves = {c: cost_curve(study, exp, scenario, c) for c, *_ in SCHEMES}
        for c, label, marker, style in SCHEMES:
            cv = [(t, s, p) for t, s, p in curves[c] if s is not None]
            if cv:
                ax.errorbar([t.mean for t, _, _ in cv], [s.mean for _, s, _ in cv],
                            yerr=[[max(s.mean - s.lo, 0) for _, s, _ in cv], [max(s.hi - s.mean, 0) for _, s, _ in cv]],
                            xerr=[[max(t.mean - t.lo, 0) for t, _, _ in cv], [max(t.hi - t.mean, 0) for t, _, _ in cv]],
                            marker=marker, ls=style, capsize=3, label=label,
                            alpha=0.85)
                for t, s, p in cv:
                    ax.annotate(f"{p.solved}/{len(p.runs)}", (t.mean, s.mean), textcoords="offset points",
                                xytext=(4, 4), fontsize=6)
            for t, s, p in curves[c]:
                tables.append([scenario, label, p.point["n"], fmt_int(mean_vertices(p)), fmt_stat(t, 3),
                               fmt_stat(s, 4), solved_cell(p)])
        best = {c: min((s.mean for _, s, p in curves[c] if s and p.solved >= 0.5 * len(p.runs)), default=None)
                for c, *_ in SCHEMES}
        reached = [b for b in best.values() if b is not None]
        level = max(reached) if reached else None
        times = {c: reach_time(curves[c], level) if level is not None else None for c, *_ in SCHEMES}
        if level is not None:
            ax.axhline(level, ls="--", color="grey", lw=0.8)
            for c, *_ in SCHEMES:
                if times[c] is not None:
                    ax.axvline(times[c], ls=":", color="grey", lw=0.8)
        ax.set_xscale("log")
        ax.set_xlabel("time (s, mean total per run)")
        ax.set_ylabel("solution cost (mean of solved runs)")
        ax.set_title(scenario, fontsize=8)
        ax.legend(title="beside each point: solved/runs", title_fontsize=7)
        ratio = times["knn"] / times["rnn-heuristic"] if times["knn"] and times["rnn-heuristic"] else None
        reach_rows.append([scenario, fmt(level, 4), *[fmt_seconds(times[c]) if times[c] is not None else "not reached"
                                                      for c, *_ in SCHEMES], fmt(ratio, 3)])
        same = identical_fraction(study, exp, scenario)
        epv = {c: float(np.mean([r["edges"] / max(r["vertices"], 1) for _, _, p in curves[c] for r in p.runs]))
               if curves[c] else None for c, *_ in SCHEMES}
        summaries.append((scenario, ratio, same, times, epv))
    fig.suptitle("Fig. 9b: Lazy-sPRM*, solution cost against time")
    body.append("### Fig. 9b: solution cost against time\n\n" +
                figures.save(fig, "fig9b_lazy_sprm_star_cost", "Fig. 9b: Lazy-sPRM*, cost against time"))
    body.append("### Table (Fig. 9b): time to reach a given cost\n\nThe level is the best mean cost that the worst "
                "scheme reaches (over points solved in at least half their runs); each scheme's time is "
                "interpolated along its own curve.\n\n" +
                table(["scenario", "cost level", *[label for _, label, *_ in SCHEMES], "K-NN / heuristic"], reach_rows))
    body.append("### Table (Fig. 9b): cost and time per n\n\n" +
                table(["scenario", "scheme", "samples", "vertices", "time [p20, p80] (s)", "cost [p20, p80]",
                       "solved/runs"], tables))
    words, agree = [], []
    mixed = "**Agrees on some scenes, differs on others.**"
    for scenario, ratio, same, times, epv in summaries:
        share = fmt(100 * same, 3) if same is not None else DASH
        heur = (f"the heuristic declines here (R-NN with and without it use the same radius in {share}% of the "
                "paired runs, so their costs coincide)" if same is not None and same >= 0.99
                else f"the heuristic projects here (the same radius in {share}% of the paired runs)")
        words.append(f"`{scenario}`: K-NN / heuristic time ratio {fmt(ratio, 3)}"
                     f"{' (a scheme did not reach the level)' if ratio is None else ''}; {heur}; edges per vertex: "
                     + ", ".join(f"{label} {fmt(epv[c], 3)}" for c, label, *_ in SCHEMES))
        if ratio is not None:
            agree.append(ratio >= 2)
    body.append(
        "**Paper vs nncd (Fig. 9b).** The paper: the heuristic \"was able to find higher-quality solutions using "
        "less samples, resulting in a tenfold speedup in obtaining a solution of a certain cost, when compared to "
        "K-NN\"; R-NN without the heuristic found no solution. "
        f"Ours: {'; '.join(words) or DASH}. "
        f"{verdict(all(agree) if agree else None) if len(set(agree)) <= 1 else mixed} "
        "Why: where the Sec. 5.3 heuristic declines (on our cubicles its projected radius is below r_n at these "
        "n, hence the identical radii) it is plain R-NN and cannot beat K-NN by the paper's margin; where it projects "
        "(random_polygons with 2 robots, R^2 x R^2 after projection) it changes the radius, and the edges per "
        "vertex above show whether that bought the denser roadmap that the paper's tenfold speed-up rests on. "
        "Each point's time is the whole run at that n (Lazy-sPRM* is not anytime here), so a scheme's curve is "
        "sampled only at the study's n.")
    return finish(study, exp, "fig9b", "Fig. 9b: Lazy-sPRM* cost against time", body)


def identical_fraction(study, exp, scenario):
    """Share of (n, seed) pairs where R-NN with and without the heuristic chose the same radius."""
    radius = {}
    for rec in study.records:
        job = rec["job"]
        if job["experiment"] == exp and job["point"].get("scenario") == scenario and "result" in rec:
            radius[(job["point"]["connect"], job["point"]["n"], job["seed"])] = rec["result"].get("radius")
    pairs = [(v, radius.get(("rnn-heuristic", n, s))) for (c, n, s), v in radius.items() if c == "rnn"]
    pairs = [(a, b) for a, b in pairs if a is not None and b is not None]
    if not pairs:
        return None
    return sum(math.isclose(a, b, rel_tol=1e-12) for a, b in pairs) / len(pairs)


def section_backends(study, figures):
    exp = "nn_backends"
    cases = []
    for p in study.of(exp):
        case = (p.point["planner"], p.point["scenario"], p.point["n"])
        if case not in cases:
            cases.append(case)
    body = [failure_note(study, exp)]
    fig, axs = axes(max(len(cases), 1), width=3.8)
    rows, words, gains = [], [], []
    for ax, case in zip(axs, cases or [None]):
        if case is None:
            no_data(ax, "no runs")
            continue
        planner, scenario, n = case
        pts = [p for p in study.of(exp, planner=planner, scenario=scenario, n=n) if p.runs]
        if not pts:
            no_data(ax, "no successful runs")
            continue
        nn = np.array([p.mean(t_nn) for p in pts])
        tot = np.array([p.mean(total) for p in pts])
        idx = np.arange(len(pts))
        ax.bar(idx, nn, color=BREAKDOWN[0][1], label="NN")
        ax.bar(idx, tot - nn, bottom=nn, color="#bbbbbb", label="everything else")
        for i, p in enumerate(pts):
            ax.text(i, tot[i], f"chi {fmt(p.mean(chi), 2)}", ha="center", va="bottom", fontsize=7)
        ax.set_xticks(idx, [p.point["nn"] for p in pts], rotation=30)
        ax.set_ylabel("total time (s, mean)")
        ax.set_title(f"{planner}\n{scenario}, n={n}", fontsize=8)
        ax.set_ylim(0, max(tot) * 1.25)
        if ax is axs[0]:
            ax.legend(fontsize=7, loc="upper left")
        best = min(tot)
        for p, t in zip(pts, tot):
            rows.append([planner, scenario, n, p.point["nn"], fmt_stat(p.stat(total)), fmt_seconds(p.mean(t_nn)),
                         fmt_stat(p.stat(chi)), fmt(t / best, 3), solved_cell(p)])
        worst = max(pts, key=lambda p: p.mean(total))
        fastest = min(pts, key=lambda p: p.mean(total))
        gain = worst.mean(total) / fastest.mean(total)
        # How much of the gap between the slowest and the fastest backend is NN time: the rest is noise
        # (other jobs on the shared cores) or the planner's own reaction to a different neighbour order.
        gap = worst.mean(total) - fastest.mean(total)
        explained = (worst.mean(t_nn) - fastest.mean(t_nn)) / gap if gap > 0 else None
        gains.append((gain, fastest.mean(chi), case))
        words.append(f"{planner} on `{scenario}`: the fastest backend ({fastest.point['nn']}, chi "
                     f"{fmt(fastest.mean(chi), 2)}) runs the whole planner {fmt(gain, 3)}x faster than the slowest "
                     f"({worst.point['nn']}), {fmt(100 * explained if explained is not None else None, 2)}% of that "
                     "gap "
                     "being NN time")
    fig.suptitle("Beyond the paper: total time per NN backend (NN part in blue)")
    body.append("### Total time per NN backend\n\n" +
                figures.save(fig, "beyond_nn_backends", "Total time per NN backend"))
    body.append("### Table: total time against the best backend\n\n" +
                table(["planner", "scenario", "n", "backend", "total [p20, p80] (s)", "NN time", "chi [p20, p80]",
                       "total / best", "solved/runs"], rows))
    if gains:
        by_chi = sorted(gains, key=lambda g: g[1])
        sensitive = by_chi[-1][0] >= by_chi[0][0] if len(by_chi) >= 2 else None
        body.append(
            "**Paper vs nncd (beyond the paper).** The paper closes: \"by developing improved NN-search techniques "
            "that are tailored for MP, the overall running time of planners in NN-sensitive settings can be "
            f"significantly reduced\". Ours: {'; '.join(words)}. The choice of NN structure pays most where chi is "
            f"highest: {'yes' if sensitive else 'no' if sensitive is not None else 'undecided'} (the case with the "
            f"largest chi gains {fmt(by_chi[-1][0], 3)}x, the one with the smallest {fmt(by_chi[0][0], 3)}x). "
            f"{verdict(sensitive)} The paper's argument bounds the gain by NN's share: a planner whose chi is far "
            "below 1 can gain little from any NN structure, so where such a case shows a large gap, the share of "
            "it that is NN time (above) says whether it is the structure or run-to-run noise on shared cores.")
    return finish(study, exp, "beyond", "Beyond the paper: chi and total time against the NN backend", body)


def section_radii(radii, path):
    if radii is None:
        return Section("radii", "Unit-ball volumes and connection radii", ["No radii file was given (--radii)."])
    if not isinstance(radii, list):
        raise ReportError(f"{path}: expected a JSON array of {{spec, n, space, dimension, ...}}")
    specs, ns = {}, sorted({r.get("n") for r in radii if isinstance(r, dict) and "n" in r})
    for i, r in enumerate(radii):
        if not isinstance(r, dict) or not {"spec", "n", "dimension", "unit_ball_volume", "r_n"} <= r.keys():
            raise ReportError(f"{path}: entry {i}: expected {{spec, n, space, dimension, unit_ball_volume, measure, "
                              f"r_n, k_n}}")
        specs.setdefault(r["spec"], {})[r["n"]] = r
    rows = []
    for spec, by_n in specs.items():
        first = next(iter(by_n.values()))
        heur = [by_n[n].get("heuristic_r_n") if n in by_n else None for n in ns]
        rows.append([f"`{spec}`", f"`{first.get('space', spec)}`", first["dimension"], fmt(first.get("measure"), 4),
                     fmt(first["unit_ball_volume"], 5), *[fmt(by_n[n]["r_n"] if n in by_n else None, 4) for n in ns],
                     *[fmt(by_n[n].get("k_n") if n in by_n else None) for n in ns],
                     *[fmt(h, 4) for h in heur],
                     f"`{first['effective_space']}`" if first.get("effective_space") else DASH])
    heads = (["spec", "space (weights)", "d", "measure", "unit-ball volume"] + [f"r_n, n={n:,}" for n in ns] +
             [f"k_n, n={n:,}" for n in ns] + [f"heuristic r_n, n={n:,}" for n in ns] + ["heuristic's space"])
    text = ("Eq. 1 with eta = 1 over the whole space (mu(X_free) = mu(X)); k_n = e (1 + 1/d) log n; the "
            "Sec. 5.3 heuristic's radius where it applies (a dash: the space is not a product the heuristic "
            "projects). The paper's Table 6 gives B(1): pi (L2(2)), 4/3 pi (L2(3)), 2 (L1(2)), 4/3 (L1(3)), "
            "2 (S1), pi (2 - sin 2) = 3.4266 (S3).")
    return Section("radii", "Unit-ball volumes and connection radii", [text, table(heads, rows)])


def section_bench(bench, path):
    if bench is None:
        return None
    if not isinstance(bench, dict) or not isinstance(bench.get("benchmarks"), list):
        raise ReportError(f"{path}: expected Google Benchmark JSON with a \"benchmarks\" array")
    families = {}  # area -> {variant: benchmarks}
    for b in bench["benchmarks"]:
        parts = str(b.get("name", "?")).split("/")
        variants = families.setdefault(parts[0], {})
        variants[parts[1] if len(parts) > 1 else ""] = variants.get(parts[1] if len(parts) > 1 else "", 0) + 1
    ctx = bench.get("context", {})
    chi_rows = [[f"`{b['name']}`", fmt(b.get("real_time")) + " " + b.get("time_unit", ""), fmt(b.get("chi")),
                 fmt(b.get("n_cd")), fmt(b.get("n_rnn"))] for b in bench["benchmarks"]
                if str(b.get("name", "")).startswith("Chi/") and "chi" in b][:12]
    text = [f"`build/bin/bench` on {ctx.get('host_name', '?')} ({ctx.get('num_cpus', '?')} CPUs, "
            f"{ctx.get('mhz_per_cpu', '?')} MHz), {ctx.get('date', '?')}; Google Benchmark library build: "
            f"{ctx.get('library_build_type', '?')}. {len(bench['benchmarks'])} benchmarks in {len(families)} areas:",
            table(["area", "benchmarks", "variants"],
                  [[f"`{k}`", sum(v.values()), ", ".join(sorted(v))] for k, v in sorted(families.items())])]
    if chi_rows:
        text += ["Whole-planner chi from the `Chi/` family (first 12):",
                 table(["benchmark", "time", "chi", "#CD", "#R-NN"], chi_rows)]
    return Section("bench", "Benchmarks (results/bench.json)", text)


def run_sources(header):
    """The headers a runs file came from: its merged shards, or itself."""
    shards = header.get("merged_from") or []
    return shards if shards else [header]


def machine_lines(header):
    """One line per distinct machine and build of the shards (a merged file
    keeps every shard's header in merged_from; load is per shard)."""
    sources = run_sources(header)
    machines, builds = {}, {}
    for h in sources:
        m, b = h.get("machine", {}) or {}, h.get("build", {}) or {}
        key = (m.get("host", "?"), m.get("cpu", "?"), m.get("cores", "?"), m.get("kernel", "?"))
        machines.setdefault(key, []).append(m.get("load_at_start"))
        bkey = (b.get("commit", "?"), b.get("CMAKE_BUILD_TYPE", "?"), b.get("CMAKE_CXX_COMPILER", "?"),
                b.get("CMAKE_CXX_FLAGS_RELEASE", "?"))
        builds.setdefault(bkey, 0)
        builds[bkey] += 1
    lines = []
    label = "Machine" if len(machines) == 1 else f"Machines ({len(machines)})"
    for (host, cpu, cores, kernel), loads in machines.items():
        known = [x for x in loads if x is not None]
        load = (fmt(known[0], 3) if len(known) == 1 else
                f"{fmt(min(known), 3)} to {fmt(max(known), 3)} over {len(known)} shards" if known else DASH)
        lines.append(f"- {label}: {host}, {cpu}, {cores} cores, kernel {kernel}, load average at start {load}.")
    label = "Build" if len(builds) == 1 else f"Builds ({len(builds)}: the shards differ)"
    for (commit, build_type, compiler, flags), n in builds.items():
        lines.append(f"- {label}: commit `{commit}`, {build_type}, {compiler} `{flags}`"
                     + (f" ({n} shards)" if len(builds) > 1 else "") + ".")
    return lines


def section_header(header, study, runs_path):
    recs = study.records
    failed = sum(1 for r in recs if "error" in r)
    seeds = {}
    for r in recs:
        job = r["job"]
        seeds.setdefault((job["experiment"], tuple(sorted(job["point"].items()))), set()).add(job["seed"])
    per_point = sorted({len(s) for s in seeds.values()})
    sources = run_sources(header)
    parallel = sorted({h.get("jobs_parallel") for h in sources if h.get("jobs_parallel") is not None})
    started = sorted(str(h["started"]) for h in sources if h.get("started"))
    lines = [
        f"- Runs file: `{os.path.basename(runs_path)}`, mode `{header.get('mode', '?')}`, manifest "
        f"`{str(header.get('manifest', '?'))[:12]}`, started {started[0] if started else '?'}"
        + (f" (first of {len(sources)} shards)" if len(sources) > 1 else "") + ".",
        *machine_lines(header),
        f"- Jobs run at once: {', '.join(map(str, parallel)) or '?'}"
        + (" (parallel jobs share the cores, caches and memory bandwidth: times are comparable within this run, "
           "not with a run at another parallelism)" if (max(parallel) if parallel else 1) > 1 else "")
        + (" (the shards differ)" if len(parallel) > 1 else "") + ".",
        f"- Runs per point: {', '.join(map(str, per_point)) or DASH}; jobs in this file: {len(recs)} of "
        f"{header.get('jobs_total', '?')} in the study; failed: {failed}.",
    ]
    for shard in header.get("merged_from", []) or []:
        sm = shard.get("machine", {})
        where = shard.get("shard", {})
        lines.append(f"- Merged shard {where.get('index', '?')}/{where.get('count', '?')}:"
                     f" {sm.get('host', '?')} ({sm.get('cpu', '?')}), {shard.get('jobs_parallel', '?')} at once, "
                     f"load {fmt(sm.get('load_at_start'), 3)}.")
    timing = (
        "How time is split (apps/plan_command.cpp, lib/include/nncd/profile/profile.hpp): `total` is the planner's "
        "wall time; `nn`, `knn`, `rnn` are nearest (with index build/insert), k-nearest and radius queries, and "
        "T_NN is their sum; `cd` is every CD call, those inside LP included, and is T_CD; `cd_in_lp` is the part "
        "of `cd` made inside LP; `lp` is every LP call including its CD calls, so `lp - cd_in_lp` is LP's own work "
        "(interpolation), outside T_CD; `graph` is graph search; `other` = total - T_NN - T_CD - graph - "
        "(lp - cd_in_lp). chi = T_NN / T_CD, as the paper (which counts CD inside LP as CD time). Times have the "
        "calibrated cost of reading the clock taken off. Each point is the mean over its runs; error bars and "
        "[p20, p80] are the 20th and 80th percentiles (linear interpolation).")
    return Section("setup", "Machine, build and method", ["\n".join(lines), timing])


# --- main ---------------------------------------------------------------------

def build_report(runs_path, radii_path, bench_path, out_dir, nncd):
    header, records = load_runs(runs_path)
    radii = load_json(radii_path, "radii") if radii_path else None
    bench = load_json(bench_path, "Google Benchmark") if bench_path else None
    study = Study(header, records)
    figures = Figures(out_dir)
    sections = [section_header(header, study, runs_path), section_mplb(study, figures),
                *(section_rrt_d(study, figures, *scene) for scene in RRT_D_SCENES),
                section_hypercube(study, figures), section_lbt(study, figures, nncd), section_res(study, figures),
                section_lazy(study, figures), section_backends(study, figures), section_radii(radii, radii_path),
                section_bench(bench, bench_path)]
    sections = [s for s in sections if s]
    toc = "\n".join(f"- [{s.title}](#{s.anchor})" for s in sections)
    text = ("# nncd study report: collision detection or nearest-neighbour search?\n\n"
            "Reproduces Kleinbort, Salzman and Halperin, WAFR 2016 (`paper/kleinbort-salzman-halperin-wafr2016.md`) "
            "with nncd; generated by `tools/report.py` from the study's runs file.\n\n" + toc + "\n\n" +
            "\n\n".join(s.markdown() for s in sections) + "\n")
    with open(os.path.join(out_dir, "report.md"), "w") as f:
        f.write(text)
    return os.path.join(out_dir, "report.md"), figures.written


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", required=True, help="the study's runs file (JSON Lines, merged)")
    ap.add_argument("--radii", help="results/radii.json")
    ap.add_argument("--bench", help="Google Benchmark JSON from build/bin/bench (optional)")
    ap.add_argument("--nncd", default=os.path.join(ROOT, "build", "bin", "nncd"),
                    help="the nncd binary, asked for each scene's obstacle complexity m")
    ap.add_argument("--out", required=True, help="output directory: report.md and figures/")
    args = ap.parse_args(argv)
    try:
        os.makedirs(args.out, exist_ok=True)
        path, written = build_report(args.runs, args.radii, args.bench, args.out, args.nncd)
    except ReportError as e:
        print(f"report: error: {e}", file=sys.stderr)
        return 2
    print(f"report: wrote {path} and {len(written)} figures (PNG + SVG) under {os.path.join(args.out, 'figures')}",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
