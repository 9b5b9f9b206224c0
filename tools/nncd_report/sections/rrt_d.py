"""Figs. 4, 5 and Table 3: RRT* on a cubicles scene against the C-space
dimension d (chi per N, time breakdown and counts at the largest N), with the
paper's Table 3 and the comparison with its claims; one section per scene."""

import numpy as np

from ..formatting import DASH, fmt, fmt_int, fmt_stat, paper_table, solved_cell, table
from ..paper import PAPER
from ..plots import breakdown_plot, chi_plot
from ..runs import cd_share, chi, mean_vertices, nn_share, t_nn, total
from ..stats import by_point, trend, verdict
from .common import counts_row, failure_note, finish, lpa_order_note, scenario_note

SOFTWARE = PAPER["paper"]["software"]
TABLE3, FIG4, FIG5 = PAPER["table3"], PAPER["fig4"], PAPER["fig5"]

# The two scenes of Figs. 4-5: our cubicles (furnished: partitions, beams,
# desks) and its open rooms (walls and doorways only), closer to OMPL.app's;
# which exact scenario each ran is read from the runs (scenario_note).
RRT_D_SCENES = [
    ("rrt_star_cubicles_d", "fig4", "", "cubicles"),
    ("rrt_star_cubicles_open_d", "fig4open", "_open", "cubicles:furniture=0 (walls and doorways only)"),
]


def section_rrt_d(study, figures, exp, anchor, suffix, scene):
    ns = study.values(exp, "N")
    body = [scenario_note(study, exp), failure_note(study, exp)]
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
    body.append(paper_table(f"Paper, Table 3 (N = {TABLE3['N']})", TABLE3["headers"], TABLE3["rows"]))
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
                       "towards a random place within its bounds, and every robot's motion must be free; the "
                       "chance of that falls geometrically with l), so each NN query searches a "
                       "tiny tree and stays cheap while every iteration still pays a CD call, which keeps chi low "
                       "there. " if stuck else
                       "The tree grows at every d, so NN queries search a real tree. ") + per_call(ok))
        chi_agree = None if tr_big.pairs < 3 else tr_big.sign == FIG4["chi_trend"] and slope_up
        # "Most of the time" read literally: NN's share above a half at the largest d.
        share_agree = None if share_tr.pairs < 3 else share_tr.sign == FIG5["nn_share_trend"] and \
            nn_share(ok[-1]) > 0.5
        body.append(
            f"**Paper vs nncd (Fig. 4, Table 3, {scene}).** The paper: {FIG4['claim']} "
            f"Ours: {'; '.join(per_n)}. The fitted slope "
            f"{'increases' if slope_up else 'does not increase'} with N "
            f"({', '.join(fmt(s) for s in slopes) or DASH} per dimension). "
            f"{verdict(chi_agree)} " + why_tree +
            f"Our #LP-A is {fmt(100 * lpa_share, 2)}% of N where the paper's equals N: {lpa_order_note(ok)}. "
            f"nncd's CD and kd-tree are both faster than {SOFTWARE} + FCL, so the absolute chi differs too.")
        body.append(
            f"**Paper vs nncd (Fig. 5, {scene}).** The paper: at N = {TABLE3['N']}, {FIG5['claim']} "
            f"Ours, at N = {fmt(big)}: NN's "
            f"share of the total {share_tr}, {fmt(100 * nn_share(ok[0]), 2)}% at d = {ok[0].point['d']} and "
            f"{fmt(100 * nn_share(ok[-1]), 2)}% at d = {ok[-1].point['d']}; CD takes {fmt(100 * cd_share(ok[-1]), 2)}% "
            f"there. {verdict(share_agree)}" +
            (" Why: unsuccessful iterations cost a CD call each but, with the tree this small, almost no NN time."
             if stuck else ""))
    return finish(study, exp, anchor, f"Figs. 4, 5, Table 3: RRT* on {scene} against d", body)


def per_call(points):
    """What an NN and a CD call cost at the smallest and largest d (and from which NN structure, over a
    tree of how many vertices): chi rises with d only where the first grows faster than the second."""
    def mean_of(p, f):
        v = [f(r) for r in p.runs]
        v = [x for x in v if x is not None]
        return float(np.mean(v)) if v else None

    def nn_us(r):
        calls = r["counts"]["nn"] + r["counts"]["knn"] + r["counts"]["rnn"]
        return 1e6 * t_nn(r) / calls if calls else None

    def cd_us(r):
        return 1e6 * r["time_s"]["cd"] / r["counts"]["cd"] if r["counts"]["cd"] else None

    def structure(p):
        names = [r.get("nn_structure") for r in p.runs if r.get("nn_structure")]
        return max(set(names), key=names.count) if names else "?"

    if len(points) < 2:
        return ""
    a, b = points[0], points[-1]
    nn = [mean_of(p, nn_us) for p in (a, b)]
    cd = [mean_of(p, cd_us) for p in (a, b)]
    if None in nn or None in cd:
        return ""
    faster = "faster" if nn[1] / nn[0] > cd[1] / cd[0] else "slower"
    return (f"From d = {a.point['d']} to {b.point['d']} an NN call takes {fmt(nn[0], 3)} to {fmt(nn[1], 3)} us "
            f"(`{structure(a)}` to `{structure(b)}`, over {fmt_int(mean_vertices(a))} to "
            f"{fmt_int(mean_vertices(b))} vertices) and a CD call {fmt(cd[0], 3)} to {fmt(cd[1], 3)} us: NN's cost "
            f"per call grows {faster} than CD's. ")
