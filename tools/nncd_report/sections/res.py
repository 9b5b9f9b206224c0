"""Fig. 8 and Table 5: RRT* on cubicles (inflated robot) against the LP
resolution RES, with the paper's Table 5 and the comparison with its claims."""

import numpy as np

from ..formatting import DASH, fmt, fmt_stat, paper_table, solved_cell, table
from ..paper import PAPER
from ..plots import chi_plot
from ..runs import chi, count
from ..stats import agree_sign, by_point, trend, verdict
from .common import counts_row, failure_note, finish, new_state_check, scenario_note

TABLE5, FIG8 = PAPER["table5"], PAPER["fig8"]


def paper_count(text):
    """'715K' -> 715000.0, '2.9K' -> 2900.0."""
    return float(text[:-1]) * 1e3 if text.endswith("K") else float(text)


def inflation_cell(p):
    """The margin the runs used: per motion (`--inflation motion`, the
    largest any checked state had) or one for every motion."""
    if all(r.get("inflation") == "motion" for r in p.runs) and p.runs:
        return f"per motion, up to {fmt(p.mean(lambda r: r.get('sweep_margin_max')))}"
    return fmt(p.mean(lambda r: r.get("margin")))


def per_lp_comparison(ok):
    """#CD in LP per LP call, ours beside the paper's at its RES values: a
    ratio free of N and of the tree's size."""
    parts = []
    for row in TABLE5["rows"]:
        ours = [p for p in ok if abs(p.point["res"] - float(row[0])) < 1e-12]
        if not ours or not ours[0].mean(count("lp")):
            continue
        mine = ours[0].mean(count("cd_in_lp")) / ours[0].mean(count("lp"))
        parts.append(f"{fmt(mine, 3)} at RES = {row[0]} (the paper: {fmt(paper_count(row[5]) / paper_count(row[4]), 3)})")
    if not parts:
        return ""
    return "Per LP call we check " + ", ".join(parts) + " states. "


def section_res(study, figures):
    exp = "rrt_star_cubicles_res"
    pts = sorted(study.of(exp), key=lambda p: p.point["res"])
    body = [scenario_note(study, exp), failure_note(study, exp)]
    note = f" ({len(study.failures(exp))} failed jobs)" if study.failures(exp) else ""
    body.append("### Fig. 8: chi of RRT* against RES\n\n" +
                chi_plot(figures, "fig8_rrt_star_chi_res", "Fig. 8: RRT* on cubicles, chi against RES (inflated robot)",
                         "RES (fraction of the space's extent)", [("RRT*", [(p.point["res"], p) for p in pts])], note))
    names = ["nn", "rnn", "cd", "lp", "cd_in_lp"]
    rows = [[p.point["res"], *counts_row(p, names), inflation_cell(p), fmt_stat(p.stat(chi)), solved_cell(p)]
            for p in pts]
    body.append("### Table 5: operation counts of RRT* against RES (means)\n\n" +
                table(["RES", "#NN", "#R-NN", "#CD", "#LP", "#CD in LP", "inflation margin", "chi [p20, p80]",
                       "solved/runs"], rows))
    body.append(paper_table(f"Paper, Table 5 (N = {TABLE5['N']})", TABLE5["headers"], TABLE5["rows"]))
    ok = [p for p in pts if p.runs]
    if len(ok) >= 2:
        tr = trend(ok, by_point("res"), chi)
        xy = [(p.point["res"], p.mean(chi)) for p in ok]
        pearson = float(np.corrcoef([a for a, _ in xy], [b for _, b in xy])[0, 1]) if len(xy) >= 3 else float("nan")
        halving = [b.mean(count("cd_in_lp")) / a.mean(count("cd_in_lp")) for a, b in zip(ok, ok[1:])
                   if a.mean(count("cd_in_lp"))]
        body.append(
            f"**Paper vs nncd (Fig. 8, Table 5).** The paper: {FIG8['quote']}; {FIG8['claim']} "
            f"Ours: chi {tr}, Pearson r of the means = {fmt(pearson, 2)}; #CD in LP changes by "
            f"{', '.join('x' + fmt(h, 2) for h in halving) or DASH} per step of RES; at RES = {ok[0].point['res']} "
            f"CD takes {fmt(1 / ok[0].mean(chi) if ok[0].mean(chi) else None, 2)} times NN's time, at RES = "
            f"{ok[-1].point['res']} {fmt(1 / ok[-1].mean(chi) if ok[-1].mean(chi) else None, 2)} times. "
            f"{verdict(agree_sign(tr, FIG8['chi_trend']))} "
            + ("Our #LP-A is about N (the new state is checked inside LP-A, as OMPL). "
               if new_state_check(ok) == "in-motion" else
               "Our #LP-A is below N (LP-A only after a valid new state, `--new-state-check separate`). ")
            + per_lp_comparison(ok))
    else:
        body.append(f"**Paper vs nncd (Fig. 8, Table 5).** The paper: {FIG8['quote']}. "
                    f"Ours: successful runs at {len(ok)} RES value(s), too few to compare (the failures "
                    "are counted above"
                    + ("; the binary the study ran predates `nncd plan --inflate`" if any("--inflate" in m for m in
                                                                                         study.failures(exp)) else "")
                    + ").")
    return finish(study, exp, "fig8", "Fig. 8, Table 5: RRT* on cubicles against RES", body)
