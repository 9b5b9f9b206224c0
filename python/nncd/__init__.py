"""nncd from Python: C-spaces, the paper's radii, NN indexes over NumPy
arrays, collision checks of poses, planning runs and the study's runs files.

    import numpy as np
    import nncd

    space = nncd.Space("SE3")                    # x, y, z, qx, qy, qz, qw
    X = space.sample(10_000, seed=1)             # (10000, 7)
    index = nncd.Index("SE3", backend="kd_tree").add(X)
    r = nncd.radius("SE3", n=10_000)["r_n"]      # Eq. 1's radius
    ids, dist = index.knn(X[:5], k=10)           # (5, 10) each, nearest first
    near = index.within(X[:5], r)                # [(ids, dist)] per query
    pairs, d = index.all_pairs(r)                # (p, 2) ids i < j
    ok = nncd.collide("data/problems/bug_trap.cfg", poses)  # bool per pose
    run = nncd.plan("rrt_star", scenario="hypercube:d=4,mu=0.25", n=2000)
    runs = nncd.read_runs("results/study/merged.jsonl")

Everything but read_runs is the C++ library: the same results as the `nncd`
CLI and the C++ API, bit for bit. A batch call (add, nearest, knn, within,
all_pairs, collide, sample, distance) is one call into C++ that loops there
with the GIL released. Bad input raises ValueError (nncd.InputError, its
subclass, for what the library refuses) naming the argument.
"""

import json as _json

from ._nncd import InputError, Space, backends, default_backend
from ._nncd import Index as _Index
from ._nncd import collide as _collide
from ._nncd import run_cli as _run_cli

__all__ = ["Space", "Index", "radius", "collide", "plan", "read_runs", "backends", "default_backend", "cli", "InputError"]


def cli(*args):
    """Runs the `nncd` CLI in this process: `cli("radius", "--space", "SE3",
    "--n", "1000")`. Returns its standard output; ValueError with its error
    message when it exits non-zero."""
    code, out, err = _run_cli([str(a) for a in args])
    if code != 0:
        raise ValueError(err.strip() or f"nncd {' '.join(map(str, args))}: exit {code}")
    return out


def radius(space, n, eta=1.0, free_measure=None):
    """The unit-ball volume, r_n of Eq. 1, k_n and the Sec. 5.3 heuristic for
    `space` (a spec string) at n samples: `nncd radius`'s JSON as a dict."""
    args = ["radius", "--space", space, "--n", int(n), "--eta", repr(float(eta))]
    if free_measure is not None:
        args += ["--free-measure", repr(float(free_measure))]
    return _json.loads(cli(*args))


class Index:
    """An NN index of one backend (nncd.backends()) over states of `space`.
    Ids are rows in the order they were added, from 0. Queries take an
    (m, state_size) array (or one state) and return NumPy arrays; results
    are sorted nearest first, ties by id, with true distances."""

    def __init__(self, space, backend=None, radius=0.0):
        """`backend`: None for nncd's default (nncd.default_backend()).
        `radius`: random_grid's query radius (the only backend that needs
        one; it answers R-NN and all-pairs at that radius, approximately)."""
        self._index = _Index(space, default_backend() if backend is None else backend, float(radius))

    @property
    def backend(self):
        return self._index.backend

    @property
    def exact(self):
        return self._index.exact

    @property
    def space(self):
        return self._index.space

    def __len__(self):
        return len(self._index)

    def add(self, states):
        """Adds the rows of `states` (into an empty index: one bulk build).
        Returns self, so that Index(...).add(X) reads as one step; the ids
        of the added rows are len(self) - n .. len(self) - 1."""
        self._index.add(states)
        return self

    def nearest(self, queries):
        """(ids, distances) of each query's nearest state, shape (m,) each."""
        return self._index.nearest(queries)

    def knn(self, queries, k):
        """(ids, distances), shape (m, min(k, len(self))) each, nearest first."""
        return self._index.knn(queries, int(k))

    def within(self, queries, r):
        """Per query, (ids, distances) of every state within distance r."""
        offsets, ids, dist = self._index.within_csr(queries, float(r))
        return [(ids[a:b], dist[a:b]) for a, b in zip(offsets[:-1], offsets[1:])]

    def all_pairs(self, r):
        """(pairs, distances): every pair i < j within r, shape (p, 2) and
        (p,), sorted by (i, j): one call, the paper's AP primitive."""
        return self._index.all_pairs(float(r))


def collide(problem, poses, checker=""):
    """Whether each pose (row of `poses`, in the problem's state layout) is
    collision-free: a bool array. `problem` is an OMPL.app .cfg file or a
    scenario spec ("cubicles:robots=2"); `checker` as `nncd collide`'s."""
    return _collide(str(problem), poses, checker)


def plan(planner, problem=None, scenario=None, **options):
    """Runs a planner as `nncd plan` does and returns its run record (the
    JSON object `nncd plan` prints) as a dict. Give `problem` (a .cfg file)
    or `scenario` (a spec); the other options are `nncd plan`'s, named with
    '_' for '-': n, iterations, connect, eta, res, step, range, nn, checker,
    seed, inflate (True), inflation ("motion" or "uniform"), time_limit,
    new_state_check, neighborhoods, stack
    ("ompl": OMPL's planner of the algorithm, the paper's stack), copies and
    copies_seed (with `problem`: its robot in that many sections)."""
    args = ["plan", "--planner", planner]
    if problem is not None:
        args += ["--problem", str(problem)]
    if scenario is not None:
        args += ["--scenario", scenario]
    for key, value in options.items():
        flag = "--" + key.replace("_", "-")
        if value is True:
            args.append(flag)
        elif value is not False and value is not None:
            args += [flag, repr(value) if isinstance(value, float) else str(value)]
    return _json.loads(cli(*args))


def read_runs(path):
    """A study runs file (tools/study.py's or `nncd merge`'s JSON Lines) as
    (header, records): the header dict and one dict per job. ValueError
    naming the file and line when a line is not JSON or the header is
    missing; a torn last line (a run killed while writing it) is skipped."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    lines = text.split("\n")
    torn = lines.pop()  # after the last newline: empty, or a line cut short
    header, records = None, []
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            value = _json.loads(line)
        except _json.JSONDecodeError as e:
            raise ValueError(f"{path}:{number}: not a JSON object ({e.msg})") from None
        if header is None:
            if not isinstance(value, dict) or "nncd_study" not in value:
                raise ValueError(f"{path}:{number}: expected the study header (an object with \"nncd_study\")")
            header = value
        else:
            records.append(value)
    if header is None:
        raise ValueError(f"{path}: empty; expected a study header on line 1"
                         + (" (the only line is cut short)" if torn.strip() else ""))
    return header, records
