"""Fig. 9b: Lazy-sPRM*'s solution cost against time for R-NN with and without
the Sec. 5.3 heuristic and for K-NN, the time each scheme takes to reach a
common cost level, and the comparison with the paper's speed-up claim."""

import math

import numpy as np

from ..formatting import DASH, fmt, fmt_int, fmt_seconds, fmt_stat, solved_cell, table
from ..paper import PAPER
from ..plots import axes, no_data
from ..runs import cost, mean_vertices, total
from ..stats import reach_time, verdict
from .common import failure_note, finish, scenario_note

FIG9B = PAPER["fig9b"]

# (connect, label, marker, line style): R-NN with and without the heuristic often coincide, so they must
# stay distinguishable when one hides the other.
SCHEMES = [("rnn-heuristic", "R-NN with the heuristic", "o", "-"), ("rnn", "R-NN without it", "x", "--"),
           ("knn", "K-NN", "s", "-")]


def cost_curve(study, exp, scenario, connect):
    """[(time Stat, cost Stat | None, Point)] along n, for one connection scheme."""
    pts = sorted(study.of(exp, scenario=scenario, connect=connect), key=lambda p: p.point["n"])
    return [(p.stat(total), p.stat(cost), p) for p in pts if p.runs]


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


def section_lazy(study, figures):
    exp = "lazy_sprm_star_cost"
    scenarios = study.values(exp, "scenario")
    body = [scenario_note(study, exp), failure_note(study, exp)]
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
    words, agree, declines, projects = [], [], [], []
    mixed = "**Agrees on some scenes, differs on others.**"
    for scenario, ratio, same, times, epv in summaries:
        share = fmt(100 * same, 3) if same is not None else DASH
        declined = same is not None and same >= 0.99
        (declines if declined else projects).append(f"`{scenario}`")
        heur = (f"the heuristic declines here (R-NN with and without it use the same radius in {share}% of the "
                "paired runs, so their costs coincide)" if declined
                else f"the heuristic projects here (the same radius in {share}% of the paired runs)")
        words.append(f"`{scenario}`: K-NN / heuristic time ratio {fmt(ratio, 3)}"
                     f"{' (a scheme did not reach the level)' if ratio is None else ''}; {heur}; edges per vertex: "
                     + ", ".join(f"{label} {fmt(epv[c], 3)}" for c, label, *_ in SCHEMES))
        if ratio is not None:
            agree.append(ratio >= 2)
    why = []
    if declines:
        why.append(f"where the Sec. 5.3 heuristic declines ({', '.join(declines)}: its projected radius is below "
                   "r_n at these n, hence the identical radii) it is plain R-NN and cannot beat K-NN by the paper's "
                   "margin")
    if projects:
        why.append(f"where it projects ({', '.join(projects)}) it changes the radius, and the edges per vertex "
                   f"above show whether that bought the denser roadmap that the paper's {FIG9B['speedup']} speed-up "
                   "rests on")
    body.append(
        f"**Paper vs nncd (Fig. 9b).** The paper: {FIG9B['claim']} "
        f"Ours: {'; '.join(words) or DASH}. "
        f"{verdict(all(agree) if agree else None) if len(set(agree)) <= 1 else mixed} "
        + (f"Why: {'; '.join(why)}. " if why else "") +
        "Each point's time is the whole run at that n (Lazy-sPRM* is not anytime here), so a scheme's curve is "
        "sampled only at the study's n.")
    return finish(study, exp, "fig9b", "Fig. 9b: Lazy-sPRM* cost against time", body)
