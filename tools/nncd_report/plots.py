"""The report's figures: matplotlib set up for reproducible output, the
writer of each figure as PNG and SVG, and the plots several sections share
(chi against x, the stacked time breakdown).

The rcParams below are what makes the output a pure function of the inputs:
SVGs with a fixed hash salt, and save() drops the PNG's software tag and the
SVG's date, so two builds match byte for byte.
"""

import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
import numpy as np  # noqa: E402

from .runs import BREAKDOWN, chi  # noqa: E402

plt.rcParams.update({"svg.hashsalt": "nncd-report", "figure.dpi": 100, "font.size": 9,
                     "axes.grid": True, "grid.alpha": 0.3, "legend.fontsize": 8})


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


CHI_LABEL = r"$\chi$ = T$_{NN}$ / T$_{CD}$"


def chi_plot(figures, name, title, xlabel, series, failed_note="", y=chi, ylabel=CHI_LABEL):
    """chi (or another per-run quantity y) against x, one curve per series: [(label, [(x, Point)])]."""
    fig, (ax,) = axes()
    drawn, values = False, []
    for label, xp in series:
        ss = [p.stat(y) for _, p in xp]
        drawn |= errorbar(ax, [x for x, _ in xp], ss, label)
        values += [s.hi for s in ss if s] + [s.lo for s in ss if s]
    if drawn:
        log_if_spans_decades(ax, values)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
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
