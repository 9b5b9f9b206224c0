"""Fig. 1, Fig. 3 and Table 2: MPLB on grid3d against the number n of valid
samples (time breakdown, chi, operation counts), with the paper's Table 2 and
the comparison with the paper's claims."""

import numpy as np

from ..formatting import DASH, fmt, fmt_int, fmt_stat, paper_table, parse_count, solved_cell, table
from ..paper import PAPER
from ..plots import breakdown_plot, chi_plot
from ..runs import cd_share, chi, count, mean_vertices, nn_share, nn_share_of_total, per_call, t_cd, t_nn
from ..stats import agree_sign, trend, verdict
from .common import counts_row, failure_note, finish

SOFTWARE, YEAR = PAPER["paper"]["software"], PAPER["paper"]["year"]
TABLE2, FIG1, FIG3 = PAPER["table2"], PAPER["fig1"], PAPER["fig3"]


# The checker a point ran on (points from before the study ran two say none:
# they were FCL's).
DEFAULT_CHECKER = "fcl"
CHECKER_WORDS = {"fcl": "FCL over the grid's triangle meshes (the paper's kind of CD)",
                 "box": "the analytic box test (exact: the grid and the robots are boxes)"}


def checker_of(p):
    return p.point.get("checker", DEFAULT_CHECKER)


def break_even(p):
    """How many CD calls an R-NN call must outweigh for NN's time to pass CD's: #CD / #R-NN."""
    rnn = p.mean(count("rnn"))
    return p.mean(count("cd")) / rnn if rnn else None


def checker_words(p):
    """One checker's largest point: the shares, the cost of a call of each kind and their ratio."""
    rnn_s, cd_s = p.mean(per_call(t_nn, count("rnn"))), p.mean(per_call(t_cd, count("cd")))
    cost_ratio = rnn_s / cd_s if rnn_s is not None and cd_s else None
    return (f"with `{checker_of(p)}`, {CHECKER_WORDS.get(checker_of(p), 'its checker')}: NN takes "
            f"{fmt(100 * nn_share(p), 2)}% of the run against CD's {fmt(100 * cd_share(p), 2)}%; an R-NN call costs "
            f"{fmt_us(rnn_s)} and a CD call {fmt_us(cd_s)}, so an R-NN call is worth {fmt(cost_ratio, 2)} CD calls")


def fmt_us(seconds):
    return DASH if seconds is None else f"{fmt(seconds * 1e6, 3)} us"


def fig1_verdict(agree):
    """Agrees where the claim holds on some checker, naming which."""
    said = [c for c, a in agree.items() if a is not None]
    if not said:
        return verdict(None)
    yes, no = [c for c in said if agree[c]], [c for c in said if not agree[c]]
    if not no or not yes:
        return verdict(bool(yes))
    return (f"**Agrees with {', '.join(f'`{c}`' for c in yes)}; differs with "
            f"{', '.join(f'`{c}`' for c in no)}.**")


def section_mplb(study, figures):
    exp = "mplb_grid3d"
    pts = sorted(study.of(exp), key=lambda p: p.point["samples"])
    checkers = sorted({checker_of(p) for p in pts}, key=lambda c: (c != DEFAULT_CHECKER, c)) or [DEFAULT_CHECKER]
    by_checker = {c: [p for p in pts if checker_of(p) == c] for c in checkers}
    body = [failure_note(study, exp)]
    for c in checkers:
        suffix = "" if c == DEFAULT_CHECKER else f"_{c}"
        xp = [(f"{fmt_int(mean_vertices(p))}", p) for p in by_checker[c]]
        body.append(f"### Fig. 1: time breakdown of MPLB on grid3d, checker `{c}`\n\n" +
                    breakdown_plot(figures, f"fig1_mplb_breakdown{suffix}",
                                   f"Fig. 1: MPLB on grid3d, time per primitive ({c})", "n (valid samples, mean)", xp))
    body.append("### Fig. 3: chi of MPLB against n\n\n" +
                chi_plot(figures, "fig3_mplb_chi", "Fig. 3: MPLB on grid3d, chi against n",
                         "n (valid samples, mean vertices)",
                         [(f"MPLB, {c}", [(mean_vertices(p), p) for p in by_checker[c]]) for c in checkers]))
    names = ["rnn", "cd", "lp", "cd_in_lp"]
    rows = [[fmt_int(mean_vertices(p)), f"{p.point['samples']:,}", f"`{c}`", *counts_row(p, names),
             fmt_stat(p.stat(chi)), solved_cell(p)] for c in checkers for p in by_checker[c]]
    body.append("### Table 2: operation counts of MPLB (means)\n\n" +
                table(["n (vertices)", "samples drawn", "checker", "#R-NN", "#CD", "#LP", "#CD in LP",
                       "chi [p20, p80]", "solved/runs"], rows))
    body.append(paper_table(f"Paper, Table 2 ({SOFTWARE}, {TABLE2['runs']} runs)", TABLE2["headers"],
                            TABLE2["rows"]))
    ok = {c: [p for p in by_checker[c] if p.runs] for c in checkers}
    main = ok[checkers[0]]
    if main:
        agree, shares, lasts = {}, [], {}
        for c in checkers:
            if not ok[c]:
                continue
            share_tr = trend(ok[c], lambda p, r: r["vertices"], nn_share_of_total)
            lasts[c] = ok[c][-1]
            agree[c] = None if share_tr.pairs < 3 else share_tr.sign == FIG1["nn_share_trend"] and \
                nn_share(lasts[c]) > cd_share(lasts[c])
            shares.append(f"with `{c}` NN's share of the total {share_tr}")
        last = lasts[checkers[0]]
        valid = np.mean([r["vertices"] / p.point["samples"] for p in main for r in p.runs])
        in_lp = last.mean(count("cd_in_lp")) / last.mean(count("cd")) if last.mean(count("cd")) else None
        paper_n, paper_rnn, paper_cd, _, paper_cd_lp = TABLE2["rows"][-1]
        paper_even = (parse_count(paper_cd) + parse_count(paper_cd_lp)) / parse_count(paper_rnn)
        body.append(
            f"**Paper vs nncd (Fig. 1).** The paper: {FIG1['claim']} "
            f"Ours: {'; '.join(shares)}. At the largest point (n = {fmt_int(mean_vertices(last))} valid "
            f"samples), {'; '.join(checker_words(lasts[c]) for c in lasts)}. {fig1_verdict(agree)} "
            f"Why: both checkers give the same answers, so their runs do the same work (Table 2) at another cost "
            f"of a CD call. NN's time passes CD's where an R-NN call costs more than #CD / #R-NN CD calls: "
            f"{fmt(break_even(last), 3)} here, where {fmt(100 * in_lp, 2) if in_lp is not None else DASH}% of the "
            f"CD calls are inside LP; in the paper's Table 2 (n = {paper_n}) {fmt(paper_even, 3)}, so where NN "
            f"dominated, an R-NN call of the paper's cost more than {fmt(paper_even, 2)} of its CD calls. "
            f"Whether NN dominates MPLB is thus a matter of the two primitives' constants, not of the algorithm. "
            f"Our grid3d's free space is smaller than the paper's: "
            f"{fmt(100 * valid, 2)}% of the samples drawn are valid (the paper's #CD outside LP is about "
            f"{TABLE2['cd_per_n']} n, so about {fmt(100 / TABLE2['cd_per_n'], 2)}%).")
        tr = trend(main, lambda p, r: r["vertices"], chi)
        chi_last = last.mean(chi)
        body.append(
            f"**Paper vs nncd (Fig. 3, Table 2).** The paper: {FIG3['claim']} "
            f"Ours (`{checkers[0]}`): chi {tr}; at the largest point chi = {fmt(chi_last)}, so NN takes "
            f"{'more' if chi_last > 1 else 'less'} time than CD there. {verdict(agree_sign(tr, FIG3['chi_trend']))} "
            f"Why the counts differ: the paper's #CD is about {TABLE2['cd_per_n']} n, ours about "
            f"{fmt(1 / valid if valid else None, 2)} n outside LP (the smaller free space); MPLB solved "
            f"{sum(p.solved for p in main)} of {sum(len(p.runs) for p in main)} runs at these n. nncd's CD and "
            f"kd-tree are both faster than {SOFTWARE} + FCL of {YEAR}, so absolute chi is not comparable, only its "
            "trend.")
    return finish(study, exp, "fig1", "Fig. 1, Fig. 3, Table 2: MPLB on grid3d against n", body)
