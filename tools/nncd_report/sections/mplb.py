"""Fig. 1, Fig. 3 and Table 2: MPLB on grid3d against the number n of valid
samples (time breakdown, chi, operation counts), with the paper's Table 2 and
the comparison with the paper's claims."""

import numpy as np

from ..formatting import fmt, fmt_int, fmt_stat, paper_table, solved_cell, table
from ..paper import PAPER
from ..plots import breakdown_plot, chi_plot
from ..runs import cd_share, chi, mean_vertices, nn_share, t_nn, total
from ..stats import agree_sign, trend, verdict
from .common import counts_row, failure_note, finish

SOFTWARE, YEAR = PAPER["paper"]["software"], PAPER["paper"]["year"]
TABLE2, FIG1, FIG3 = PAPER["table2"], PAPER["fig1"], PAPER["fig3"]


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
    body.append(paper_table(f"Paper, Table 2 ({SOFTWARE}, {TABLE2['runs']} runs)", TABLE2["headers"],
                            TABLE2["rows"]))
    ok = [p for p in pts if p.runs]
    if ok:
        tr = trend(ok, lambda p, r: r["vertices"], chi)
        share_tr = trend(ok, lambda p, r: r["vertices"], lambda r: t_nn(r) / total(r) if total(r) > 0 else None)
        last = ok[-1]
        valid = np.mean([r["vertices"] / p.point["samples"] for p in ok for r in p.runs])
        chi_last = last.mean(chi)
        agree = None if share_tr.pairs < 3 else share_tr.sign == FIG1["nn_share_trend"] and \
            nn_share(last) > cd_share(last)
        body.append(
            f"**Paper vs nncd (Fig. 1).** The paper: {FIG1['claim']} "
            f"Ours: NN's share of the total {share_tr}; at the largest point (n = {fmt_int(mean_vertices(last))} "
            f"valid samples) NN takes {fmt(100 * nn_share(last), 2)}% of the run against CD's "
            f"{fmt(100 * cd_share(last), 2)}%. "
            f"{verdict(agree)} "
            f"Why the sizes differ: our grid3d's free space is small, {fmt(100 * valid, 2)}% of the samples drawn "
            "are valid, so the study draws about ten times n samples and the CD of invalid samples weighs more "
            f"than in the paper; our largest quick-mode n is below the paper's {TABLE2['rows'][-1][0]}.")
        body.append(
            f"**Paper vs nncd (Fig. 3, Table 2).** The paper: {FIG3['claim']} "
            f"Ours: chi {tr}; at the largest point chi = {fmt(chi_last)}, so NN takes "
            f"{'more' if chi_last > 1 else 'less'} time than CD there. {verdict(agree_sign(tr, FIG3['chi_trend']))} "
            f"Why the counts differ: the paper's #CD is about {TABLE2['cd_per_n']} n, ours about "
            f"{fmt(1 / valid if valid else None, 2)} "
            f"n (the small free space); MPLB solved {sum(p.solved for p in ok)} of {sum(len(p.runs) for p in ok)} "
            "runs at these n, and its #LP and #CD in LP stay far below the paper's (Table 2 above), which leaves "
            f"CD to the samples' checks. nncd's CD and kd-tree are both faster than {SOFTWARE} + FCL of {YEAR}, so "
            "absolute chi is not comparable, only its trend.")
    return finish(study, exp, "fig1", "Fig. 1, Fig. 3, Table 2: MPLB on grid3d against n", body)
