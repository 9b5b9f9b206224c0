"""Beyond the paper: chi and the whole planner's total time against the NN
backend (linear, kd-tree, GNAT, CGAL), testing the paper's closing claim that
better NN structures cut the running time where NN matters."""

import numpy as np

from ..formatting import fmt, fmt_seconds, fmt_stat, solved_cell, table
from ..paper import PAPER
from ..plots import axes, no_data
from ..runs import BREAKDOWN, chi, t_nn, total
from ..stats import verdict
from .common import failure_note, finish

BEYOND = PAPER["beyond"]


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
            f"**Paper vs nncd (beyond the paper).** The paper closes: {BEYOND['claim']} "
            f"Ours: {'; '.join(words)}. The choice of NN structure pays most where chi is "
            f"highest: {'yes' if sensitive else 'no' if sensitive is not None else 'undecided'} (the case with the "
            f"largest chi gains {fmt(by_chi[-1][0], 3)}x, the one with the smallest {fmt(by_chi[0][0], 3)}x). "
            f"{verdict(sensitive)} The paper's argument bounds the gain by NN's share: a planner whose chi is far "
            "below 1 can gain little from any NN structure, so where such a case shows a large gap, the share of "
            "it that is NN time (above) says whether it is the structure or run-to-run noise on shared cores.")
    return finish(study, exp, "beyond", "Beyond the paper: chi and total time against the NN backend", body)
