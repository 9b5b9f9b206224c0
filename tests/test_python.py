"""The Python package against the C++ library and the CLI (pytest).

  PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/test_python.py

Every NN backend's answers equal a brute-force scan over the space's own
distance (and the linear backend's); radius, collide and plan equal the
`nncd` binary's output; bad input is a ValueError naming what was wrong.
ctest runs it as python.pytest with NNCD_BIN pointing at the build's nncd.
"""

import json
import os
import subprocess

import numpy as np
import pytest

import nncd

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NNCD_BIN = os.environ.get("NNCD_BIN", os.path.join(ROOT, "build", "bin", "nncd"))
TIMED = {"time_s", "chi", "clock_overhead_ns", "timing_notes"}

SPECS = ["R3", "SO3", "SE3", "SE2^2", "R2:1xSO2:0.5xR3"]
EXACT = [b for b in nncd.backends() if b != "random_grid"]


def cli(*args):
    proc = subprocess.run([NNCD_BIN, *map(str, args)], capture_output=True, text=True, check=True)
    return proc.stdout


def brute(space, X, q):
    """Distances from q to every row of X, by the space's own distance."""
    return space.distance(X, q)


def sorted_by_distance(d, ids):
    order = np.lexsort((ids, d))  # by distance, ties by id
    return ids[order], d[order]


@pytest.fixture(scope="module", params=SPECS)
def data(request):
    space = nncd.Space(request.param)
    X = space.sample(600, seed=3)
    Q = space.sample(40, seed=4)
    return request.param, space, X, Q


def test_space_shapes_and_determinism():
    se3 = nncd.Space("SE3")
    assert (se3.state_size, se3.dimension, se3.spec) == (7, 6, "SE3")
    a, b = se3.sample(100, seed=9), se3.sample(100, seed=9)
    assert a.shape == (100, 7) and np.array_equal(a, b)
    assert not np.array_equal(a, se3.sample(100, seed=10))
    assert np.allclose(np.linalg.norm(a[:, 3:], axis=1), 1.0)  # unit quaternions
    assert np.all(se3.distance(a, a) < 1e-7)  # acos of a dot product rounded just below 1
    r3 = nncd.Space("R3")
    x, y = r3.sample(50, seed=1), r3.sample(50, seed=2)
    assert np.allclose(r3.distance(x, y), np.linalg.norm(x - y, axis=1), rtol=1e-14, atol=0)


@pytest.mark.parametrize("backend", EXACT)
def test_exact_backends_equal_brute_force(data, backend):
    spec, space, X, Q = data
    index = nncd.Index(spec, backend=backend).add(X[:400])
    index.add(X[400:])  # the rest one by one into a built index
    assert len(index) == len(X) and index.exact and index.backend == backend
    ids = np.arange(len(X))
    r = np.quantile(space.distance(X, X[0]), 0.05)
    nn_ids, nn_d = index.nearest(Q)
    k_ids, k_d = index.knn(Q, 7)
    within = index.within(Q, r)
    for i, q in enumerate(Q):
        d = brute(space, X, q)
        want_ids, want_d = sorted_by_distance(d, ids)
        assert nn_ids[i] == want_ids[0] and nn_d[i] == want_d[0]
        assert np.array_equal(k_ids[i], want_ids[:7]) and np.array_equal(k_d[i], want_d[:7])
        keep = want_d <= r
        assert np.array_equal(within[i][0], want_ids[keep]) and np.array_equal(within[i][1], want_d[keep])
    pairs, pd = index.all_pairs(r)
    want = [(i, j) for i in range(len(X)) for j in np.nonzero(brute(space, X, X[i]) <= r)[0] if i < j]
    assert [tuple(p) for p in pairs] == want
    assert np.array_equal(pd, space.distance(X[pairs[:, 0]], X[pairs[:, 1]]))


def test_random_grid_reports_only_true_neighbours():
    space = nncd.Space("SE3")
    X = space.sample(2000, seed=5)
    r = 0.4
    index = nncd.Index("SE3", backend="random_grid", radius=r).add(X)
    assert not index.exact
    pairs, d = index.all_pairs(r)
    exact, _ = nncd.Index("SE3", backend="linear").add(X).all_pairs(r)
    assert len(pairs) > 0 and {tuple(p) for p in pairs} <= {tuple(p) for p in exact}
    assert np.all(d <= r) and np.array_equal(d, space.distance(X[pairs[:, 0]], X[pairs[:, 1]]))


def test_radius_equals_the_cli():
    for spec, n in [("SE3", 1000), ("SE2^8", 50000), ("R2:1xSO2:0.5xR3", 777)]:
        assert nncd.radius(spec, n) == json.loads(cli("radius", "--space", spec, "--n", n))
    assert nncd.radius("SE3", 1000, eta=2.0)["r_n"] > nncd.radius("SE3", 1000)["r_n"]


def test_collide_equals_the_cli(tmp_path):
    cfg = os.path.join(ROOT, "data", "problems", "bug_trap.cfg")
    rng = np.random.default_rng(2)
    poses = np.column_stack([rng.uniform(-6, 6, (300, 3)), rng.normal(size=(300, 4))])
    poses[:, 3:] /= np.linalg.norm(poses[:, 3:], axis=1, keepdims=True)
    csv = tmp_path / "poses.csv"
    np.savetxt(csv, poses, delimiter=",", fmt="%.17g")
    want = np.array([line == "1" for line in cli("collide", "--problem", cfg, "--poses", csv).split()])
    got = nncd.collide(cfg, poses)
    assert got.dtype == bool and np.array_equal(got, want) and 0 < got.sum() < len(got)
    scene = nncd.collide("cubicles:robots=1", np.array([[0.0] * 7]))  # out of bounds or in a wall: answers
    assert scene.shape == (1,)


def test_plan_equals_the_cli():
    args = dict(scenario="hypercube:d=4,mu=0.25", n=1500, seed=3, connect="knn")
    got = nncd.plan("rrt_star", **args)
    want = json.loads(cli("plan", "--planner", "rrt_star", "--scenario", args["scenario"], "--n", 1500, "--seed", 3,
                          "--connect", "knn"))
    strip = lambda r: {k: v for k, v in r.items() if k not in TIMED}
    assert got["solved"] and strip(got) == strip(want)


def test_plan_inflation_modes():
    args = dict(scenario="hypercube:d=2,mu=0.25", n=300, seed=2, res=0.05, inflate=True)
    motion = nncd.plan("rrt_star", **args)
    uniform = nncd.plan("rrt_star", inflation="uniform", **args)
    assert motion["inflation"] == "motion" and motion["margin"] == 0 and motion["sweep_margin_max"] > 0
    assert uniform["inflation"] == "uniform" and uniform["margin"] > 0 and "sweep_margin_max" not in uniform


def test_plan_on_the_ompl_stack():
    got = nncd.plan("rrt_star", scenario="hypercube:d=2,mu=0.25", n=800, seed=2, stack="ompl")
    assert got["stack"] == "ompl" and got["ompl_planner"] == "RRTstar" and got["solved"]
    assert got["counts"]["nn"] == 800


def test_read_runs(tmp_path):
    path = tmp_path / "runs.jsonl"
    path.write_text('{"nncd_study": 1, "mode": "tiny"}\n{"job": {"index": 0}}\n{"job": {"index": 1}}\n{"job": {"ind')
    header, records = nncd.read_runs(path)
    assert header["mode"] == "tiny" and [r["job"]["index"] for r in records] == [0, 1]
    path.write_text('{"nncd_study": 1}\nnot json\n')
    with pytest.raises(ValueError, match=r"runs.jsonl:2"):
        nncd.read_runs(path)
    path.write_text('{"job": 1}\n')
    with pytest.raises(ValueError, match="study header"):
        nncd.read_runs(path)


def test_bad_input_is_a_value_error_naming_it():
    with pytest.raises(ValueError, match="SE4"):
        nncd.Space("SE4")
    with pytest.raises(ValueError, match="octree"):
        nncd.Index("SE3", backend="octree")
    index = nncd.Index("SE3")
    with pytest.raises(ValueError, match="empty"):
        index.nearest(np.zeros(7))
    with pytest.raises(ValueError, match=r"add: expected an array of shape \(n, 7\)"):
        index.add(np.zeros((3, 6)))
    with pytest.raises(ValueError, match="radius"):
        index.within(np.zeros(7), -1.0)
    with pytest.raises(ValueError, match="--planner"):
        nncd.plan("prm", scenario="grid3d")
    with pytest.raises(ValueError, match="no_such.cfg"):
        nncd.collide("no_such.cfg", np.zeros((1, 7)))


def test_an_index_naming_no_backend_gets_the_default():
    assert nncd.default_backend() in nncd.backends()
    assert nncd.Index("SE3").backend == nncd.default_backend()
