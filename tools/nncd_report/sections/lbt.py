"""Fig. 7 and Table 4: LBT-RRT on random_polygons against the obstacle
complexity m (asked of `nncd scene`), with the paper's Table 4 and the
comparison with its claims on chi and on the counts."""

import json
import os
import subprocess

from ..formatting import fmt, fmt_int, fmt_stat, paper_table, solved_cell, table
from ..paper import PAPER
from ..plots import chi_plot
from ..runs import chi, count, mean_vertices
from ..stats import agree_sign, by_point, trend, trend_word, verdict
from .common import counts_row, failure_note, finish

SOFTWARE = PAPER["paper"]["software"]
TABLE4, FIG7 = PAPER["table4"], PAPER["fig7"]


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
    body.append(paper_table(f"Paper, Table 4 (N = {TABLE4['N']})", TABLE4["headers"], TABLE4["rows"]))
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
        paper_counts = ", ".join(trend_word(FIG7["count_trends"][c]) for c in ("lp", "cd_in_lp", "rnn"))
        body.append(
            f"**Paper vs nncd (Fig. 7, Table 4).** The paper: {FIG7['claim']} "
            f"Ours: {'; '.join(per_seq)}. {verdict(agree_sign(tr, FIG7['chi_trend']))} Counts against m: "
            f"#LP {lp_tr.word}, #CD in LP {cdlp_tr.word}, #R-NN {rnn_tr.word} (the paper: {paper_counts}). "
            f"Why: our random_polygons scene is more cluttered per robot than OMPL.app's, so with 8 robots the tree "
            f"grows from {fmt(mean_vertices(empty[0]) if empty else None)} vertices in the empty scene to "
            f"{fmt(mean_vertices(dense))} with {dense.point['polygons']} polygons: R-NN calls (one per extension) "
            f"and rewiring LPs shrink with it, which is why #LP {lp_tr.word.split(' (')[0]} here where the "
            f"paper's {trend_word(FIG7['count_trends']['lp'])} "
            "(there, few obstacles mean little rewiring; here, few obstacles mean a large tree). nncd's CD is "
            f"several times faster than {SOFTWARE} + FCL, so the absolute chi differs.")
    return finish(study, exp, "fig7", "Fig. 7, Table 4: LBT-RRT on random_polygons against m", body)
