"""Fig. 6a and 6b: sPRM* on the d-hypercube with R-NN and K-NN, one curve per
obstacle measure mu (chi, its table, the counts), and the comparison with the
paper's claims, with what moves chi between the smallest and largest d."""

import numpy as np

from ..formatting import DASH, fmt, fmt_int, fmt_stat, solved_cell, table
from ..paper import PAPER
from ..plots import chi_plot
from ..runs import chi, count, mean_vertices, t_nn
from ..stats import by_point, peak, trend, verdict
from .common import counts_row, failure_note, finish

SOFTWARE = PAPER["paper"]["software"]
FIG6A, FIG6B = PAPER["fig6a"], PAPER["fig6b"]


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
        pk = peak([(x, p.mean(chi)) for x, p in xp if p.runs])
        if pk is not None:
            peaks[label] = pk
            words.append(f"{label}: {peak_words(pk, 'd')}")
    if len(peaks) >= 2:
        tops = [v.value for v in peaks.values()]
        locs = [v.x for v in peaks.values()]
        rises = all(b > a for a, b in zip(tops, tops[1:]))
        moves = all(b >= a for a, b in zip(locs, locs[1:])) and locs[-1] > locs[0]
        words.append(f"the peak value {'rises' if rises else 'does not rise'} with mu and its d "
                     f"{'moves up' if moves else 'does not move up'}")
    rnn_agree = None
    if peaks:
        interior = sum(v.inside for v in peaks.values())
        rnn_agree = interior >= (len(peaks) + 1) // 2
    knn_trends = [(label, trend([p for _, p in xp if p.runs], by_point("d"), chi)) for label, xp in curves["knn"]]
    higher = []
    for (label, kxp), (_, rxp) in zip(curves["knn"], curves["rnn"]):
        r_at = {x: p.mean(chi) for x, p in rxp if p.runs}
        pairs = [(p.mean(chi), r_at[x]) for x, p in kxp if p.runs and x in r_at]
        if pairs:
            higher.append(sum(k > r for k, r in pairs) / len(pairs))
    knn_agree = None if not knn_trends or all(t.pairs < 3 for _, t in knn_trends) else \
        sum(t.sign == FIG6B["chi_trend"] for _, t in knn_trends) > len(knn_trends) / 2
    body.append(
        f"**Paper vs nncd (Fig. 6a).** The paper expects and sees {FIG6A['claim']} "
        f"Ours, R-NN: {'; '.join(words) or DASH}. {verdict(rnn_agree)} "
        f"What moves chi, from the smallest to the largest d: {growth(curves['rnn'])}. The quick study's n and "
        f"d range are smaller than the paper's (n = {FIG6A['n']}, d up to {FIG6A['d_max']} in the full study); "
        "nncd's CD on the "
        f"hypercube is an O(d) box test and its kd-tree is faster than {SOFTWARE}'s structures, so absolute chi "
        "differs.")
    body.append(
        f"**Paper vs nncd (Fig. 6b).** The paper: {FIG6B['claim']} "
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


def peak_words(pk, x):
    """"peak chi 29.1 at d = 2 (at an end of the range)"."""
    return f"peak chi {fmt(pk.value)} at {x} = {pk.x} ({'inside the range' if pk.inside else 'at an end of the range'})"
