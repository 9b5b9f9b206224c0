"""The study's runs grouped by experiment and point (Study, Point), and the
quantities the report reads from one run (T_NN, chi, total time, counts, cost,
the time breakdown).

Every section asks these for its numbers, so what T_NN or "other time" means is
written once, next to the record format it reads.
"""

from dataclasses import dataclass, field

from .stats import stat


@dataclass
class Point:
    """One point of an experiment: its successful runs and its failed jobs."""
    point: dict
    runs: list = field(default_factory=list)  # results
    failed: list = field(default_factory=list)  # error messages

    def stat(self, metric):
        return stat([metric(r) for r in self.runs])

    def mean(self, metric, default=None):
        s = self.stat(metric)
        return s.mean if s else default

    @property
    def solved(self):
        return sum(1 for r in self.runs if r.get("solved"))


class Study:
    def __init__(self, header, records):
        self.header = header
        self.records = records
        self.points = {}  # experiment -> {point key: Point}, in job index order
        for rec in records:
            job = rec["job"]
            key = tuple(sorted(job["point"].items()))
            p = self.points.setdefault(job["experiment"], {}).setdefault(key, Point(job["point"]))
            if "result" in rec:
                p.runs.append(rec["result"])
            else:
                p.failed.append(str(rec["error"]))

    def of(self, experiment, **where):
        """The points of an experiment whose point matches `where`, with runs or failures."""
        return [p for p in self.points.get(experiment, {}).values()
                if all(p.point.get(k) == v for k, v in where.items())]

    def values(self, experiment, key):
        return sorted({p.point[key] for p in self.of(experiment) if key in p.point}, key=str_sort)

    def failures(self, experiment):
        return [m for p in self.of(experiment) for m in p.failed]


def str_sort(x):
    return (0, x, "") if isinstance(x, (int, float)) else (1, 0, str(x))


# The quantities of one run. T_NN = nearest + k-NN + R-NN + all pairs (chi's
# numerator; the record's nn_total); T_CD = every CD call, inside LP or not
# (chi's denominator).
def t_nn(r):
    t = r["time_s"]
    return t["nn"] + t["knn"] + t["rnn"] + t.get("ap", 0.0)


def t_cd(r):
    return r["time_s"]["cd"]


def nn_share_of_total(r):
    """T_NN over the planner's whole wall time, one run."""
    return t_nn(r) / total(r) if total(r) > 0 else None


def per_call(seconds, calls):
    """Seconds per call of one run: seconds(r) / calls(r)."""
    return lambda r: seconds(r) / calls(r) if calls(r) else None


def chi(r):
    return r["chi"]


def total(r):
    return r["time_s"]["total"]


def count(name):
    return lambda r: r["counts"][name]


def cost(r):
    return r["cost"] if r.get("solved") else None


def mean_vertices(p):
    return p.mean(lambda r: r["vertices"])


# Fig. 1 / Fig. 5: the total split into parts that add up to it (profile.hpp:
# other = total - NN - CD - graph - (LP - CD in LP)).
BREAKDOWN = [
    ("NN (nearest, k-NN, R-NN, AP)", "#1f77b4", t_nn),
    ("CD outside LP", "#d62728", lambda r: r["time_s"]["cd"] - r["time_s"]["cd_in_lp"]),
    ("CD inside LP", "#ff9896", lambda r: r["time_s"]["cd_in_lp"]),
    ("LP's own work (interpolation)", "#ffbb78", lambda r: max(r["time_s"]["lp"] - r["time_s"]["cd_in_lp"], 0.0)),
    ("graph search", "#2ca02c", lambda r: r["time_s"]["graph"]),
    ("other", "#c7c7c7", lambda r: r["time_s"]["other"]),
]


def nn_share(p):
    """NN's share of the summed breakdown at a point (mean times)."""
    parts = [p.mean(f, 0.0) for _, _, f in BREAKDOWN]
    return parts[0] / sum(parts) if sum(parts) > 0 else None


def cd_share(p):
    parts = [p.mean(f, 0.0) for _, _, f in BREAKDOWN]
    return (parts[1] + parts[2]) / sum(parts) if sum(parts) > 0 else None
