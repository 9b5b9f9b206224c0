"""The statistics of the report and the decisions taken from them.

A point's summary (mean and 20th / 80th percentiles, as the paper's Sec. 4.1),
rank-correlation trends, and the verdict words: the agreement with the paper is
decided here, by code from the data, so the report's words stay true when the
data change.
"""

import math
from dataclasses import dataclass

import numpy as np
from scipy import stats as sstats

from .formatting import DASH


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


def trend_word(sign):
    """The word a decided Trend of this sign prints, for a trend the paper states (+1 or -1)."""
    return {1: "rises", -1: "falls"}[sign]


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


@dataclass
class Peak:
    """Where a curve of (x, mean y) peaks: x, the value there, and whether it is inside the range (not at
    its first or last x): the shape of Fig. 6a's claim, a rise, a peak and a convergence."""
    x: float
    value: float
    inside: bool


def peak(xy):
    """The Peak of [(x, y)] sorted by x; None below three points."""
    if len(xy) < 3:
        return None
    x, value = max(xy, key=lambda t: t[1])
    return Peak(x, value, x not in (xy[0][0], xy[-1][0]))
