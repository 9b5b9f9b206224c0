#!/usr/bin/env python3
"""The study: every experiment of the paper as a list of independent jobs.

A job is one `nncd plan` run: (experiment, point, seed) -> argv. The list is
a pure function of the mode (quick or full) and the seed count, so that any
machine, shard or rerun enumerates the very same jobs in the same order and
with the same index; its sha256 (the "manifest") ties shards together.

  tools/study.py [--full | --tiny] [--seeds K] [--only EXP,...] [--jobs N] [--shard i/N]
                 [--out DIR] [--nncd PATH] [--fresh] [--list] [--omplapp DIR]

--omplapp DIR (or $NNCD_OMPLAPP): an OMPL.app resources/ folder. The
single-robot experiments (Fig. 8, Fig. 9b's cubicles) then run on
DIR/3D/cubicles.cfg and its meshes, and Figs. 4-5 on the furnished scene on
l copies of its robot in sections of its world (`nncd plan --copies l`); the
others stay on nncd's scenes. The job list, and so the manifest,
is then a function of DIR's path too: shards must name the same one.

writes DIR/runs.jsonl (or DIR/runs.shard-<i>-of-<N>.jsonl), JSON Lines:
  line 1  header: {"nncd_study": 1, "mode", "manifest", "jobs_total",
          "shard": {"index", "count"}, "jobs_parallel", "machine", "build",
          "started"}
  then    one line per job, in completion order:
          {"job": {"index", "id", "experiment", "point", "seed", "argv",
                   "log": {"experiment", "planner"}},
           "wall_s", and "result" (what `nncd plan` printed) or "error"}
`nncd merge` joins shard files (sorted by index) and writes OMPL benchmark
logs; tools/report.py turns a merged file into plots and results/report.md.

Resuming: when the runs file exists and its header is the same study (the
manifest), mode, shard and nncd binary (its sha256), the finished jobs in it
are kept and only the others run (a torn last line, from a kill while it
was written, is dropped): the same command picks up after a time limit, a
preemption or a crash. Another study, shard or binary starts over, and so
does --fresh.

Jobs run as separate processes, `--jobs N` at a time. With N > 1 they share
the machine's cores, caches and memory bandwidth: primitives' times stay
comparable within a run (every job sees the same contention), which is why
the header records N. A progress bar with the time left goes to stderr.
"""

import argparse
import concurrent.futures
import datetime
import hashlib
import json
import os
import platform
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field

STUDY_FORMAT = 1
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@dataclass
class Job:
    experiment: str
    point: dict
    seed: int
    argv: list
    log_experiment: str
    log_planner: str
    est_s: float  # rough cost, seconds: weights the progress bar's estimate
    index: int = -1
    id: str = ""

    def record(self):
        return {"index": self.index, "id": self.id, "experiment": self.experiment, "point": self.point,
                "seed": self.seed, "argv": self.argv,
                "log": {"experiment": self.log_experiment, "planner": self.log_planner}}


@dataclass
class Experiment:
    """One experiment of the paper: the figures and tables its runs feed."""
    name: str
    figures: str  # e.g. "Fig. 4, Fig. 5, Table 3"
    build: object  # (mode, Scenes) -> [(point, argv without --seed, log experiment, log planner, est_s)]
    seeds: dict = field(default_factory=lambda: {"quick": 5, "full": 50})


def plan(planner, scenario, n, *extra):
    return ["plan", "--planner", planner, *scene_args(scenario), "--n", str(n), *map(str, extra)]


class Scenes:
    """Where the cubicles experiments' single robot plans: nncd's scenario, or
    OMPL.app's own cubicles.cfg when the user has it (--omplapp DIR)."""

    def __init__(self, omplapp=None):
        self.cfg = None
        if omplapp:
            cfg = os.path.abspath(os.path.join(omplapp, "3D", "cubicles.cfg"))
            if not os.path.isfile(cfg):
                raise SystemExit(f"study: --omplapp {omplapp}: no 3D/cubicles.cfg there (expected OMPL.app's "
                                 "resources/ folder, which has 3D/cubicles.cfg beside its meshes)")
            self.cfg = cfg

    def one_robot(self, scenario):
        """OMPL.app's cubicles.cfg in place of a one-robot cubicles scenario, when given."""
        return PROBLEM_PREFIX + self.cfg if self.cfg else scenario

    def robots(self, scenario, robots):
        """OMPL.app's cubicles.cfg with `robots` copies of its robot, each in its own section of its world
        (`nncd plan --copies`), in place of a cubicles scenario with that many robots, when given."""
        if not self.cfg:
            return scenario
        return PROBLEM_PREFIX + self.cfg + (f"{COPIES}{robots}" if robots > 1 else "")


# A scene that is an OMPL.app problem file: "--problem PATH [--copies L]" in the argv.
PROBLEM_PREFIX, COPIES = "problem:", "?copies="


def scene_args(scene):
    if not scene.startswith(PROBLEM_PREFIX):
        return ["--scenario", scene]
    path, _, copies = scene[len(PROBLEM_PREFIX):].partition(COPIES)
    return ["--problem", path] + (["--copies", copies] if copies else [])


def scene_label(scene):
    """How a point names its scene: the scenario spec, or omplapp:<file>[?copies=L]."""
    return "omplapp:" + os.path.basename(scene) if scene.startswith(PROBLEM_PREFIX) else scene


# The paper's batch planners query one R-NN per vertex (its footnote: "AP can
# be replaced by a series of n R-NN queries"; Table 2's #R-NN ~ 2n for MPLB),
# so its experiments run them so; nncd's default, one AP call, is measured in
# the NN-backend section and in bench (Chi/<planner>_per_vertex).
PAPER_BATCH = ("--neighborhoods", "per-vertex")


# The paper's software stack: OMPL's planner of the same algorithm, OMPL's
# GNAT and motion validator, nncd's checker underneath (`nncd plan --stack
# ompl`; nncd/ompl/planners.hpp). Its experiments are named <nncd's>_ompl
# and have the same points, so the report sets the two stacks side by side.
OMPL_STACK = ("--stack", "ompl")
# The paper's stack in full where nothing is inflated: FCL as OMPL.app calls
# it underneath OMPL's planner, GNAT and motion validator.
OMPLAPP_CHECKER = ("--checker", "omplapp_fcl")


def point_key(point):
    return ",".join(f"{k}={v}" for k, v in point.items())


# --- the experiments ----------------------------------------------------------
# Sizes: "full" is the paper's (Sec. 4: 50 runs, its n / N / d / m / RES);
# "quick" keeps every curve's shape with fewer and smaller points so that the
# whole study runs in about ten minutes on two cores. Where our scenario
# differs from the paper's (grid3d's free space is small: few samples are
# valid), the samples drawn are scaled so that the valid ones, the paper's n,
# land near its values; the report plots against the measured vertices.

def mplb_grid3d(mode, scenes):
    # Fig. 1, Fig. 3, Table 2: MPLB on the 3D grid against n, the valid
    # samples (the paper's 1,600 ... 12,800). On grid3d:cells=2 about 1
    # sample in 11 is valid, so the samples drawn are ~11 n; MPLB solves
    # from ~1,700 valid samples, and its LP counts are the paper's order.
    # Every point runs on two exact checkers that give the same answers, so
    # the same runs at two costs of a CD call: FCL over the grid's triangle
    # meshes (the paper's kind of CD) and the analytic box test (the grid is
    # boxes; ~25x cheaper a call). Fig. 1's shares hang on that cost: NN
    # takes more time than CD once an R-NN call costs more than #CD / #R-NN
    # CD calls (the report computes both).
    ns = [5000, 10000, 20000, 40000, 80000] if mode == "quick" else [20000, 40000, 80000, 160000]
    scenario = "grid3d:cells=2"
    return [({"samples": n, "checker": checker},
             plan("mplb", scenario, n, *PAPER_BATCH, "--checker", checker),
             f"mplb_grid3d {scenario} samples={n} checker={checker}", "nncd_mplb",
             n / (2300 if checker == "fcl" else 5000))
            for checker in MPLB_CHECKERS for n in ns]


# Fig. 1's two checkers: the default one first (the report's main series).
MPLB_CHECKERS = ("fcl", "box")


QUICK_ITERATIONS = (2000, 5000, 10000, 20000)


def rrt_star_against_d(name, scene, on_omplapp=False, quick_iterations=QUICK_ITERATIONS):
    """Fig. 4, Fig. 5, Table 3: RRT* on a cubicles scene, l = 1..6 robots
    (d = 6 l; the paper's l = 2..6, l = 1 as a reference where the tree
    grows), for several N (Fig. 5 and Table 3 at the largest); on OMPL.app's
    cubicles.cfg, with l copies of its robot in sections of its world, when
    the user has it and on_omplapp."""
    def build(mode, scenes):
        iterations = list(quick_iterations) if mode == "quick" else [10000, 20000, 40000, 80000]
        out = []
        for robots in range(1, 7):
            for n in iterations:
                scenario = f"{scene}robots={robots}"
                if on_omplapp:
                    scenario = scenes.robots(scenario, robots)
                out.append(({"robots": robots, "d": 6 * robots, "N": n}, plan("rrt_star", scenario, n),
                            f"{name} {scene_label(scenario)} N={n}", "nncd_rrt_star", n / 2.5e4))
        return out
    return build


# The paper's set-up: "robots are placed in different sections of the
# workspace and can reach their target with little robot-robot interaction",
# so each robot is bounded by its own section (sections=1), at OMPL.app's
# cubicles scale (scale=25: a floor 750 units across, a robot of radius ~21,
# where translations outweigh rotations in the metric as there). Our
# furnished cubicles (partitions, beams, desks) is more cluttered per robot
# than OMPL.app's: with l >= 2 robots RRT* rarely extends there. Its open
# rooms (furniture=0: walls and doorways only) are closer to OMPL.app's; the
# study runs both. There the tree grows at every d, and Fig. 5's claim is
# the paper's at N = 80K, so quick mode goes on to N = 40K (a run of 1-7 s).
CUBICLES = "cubicles:scale=25,sections=1,"
OPEN_ROOMS = CUBICLES + "furniture=0,"
OPEN_ROOMS_QUICK = QUICK_ITERATIONS + (40000,)
rrt_star_cubicles_d = rrt_star_against_d("rrt_star_cubicles_d", CUBICLES, on_omplapp=True)
rrt_star_cubicles_open_d = rrt_star_against_d("rrt_star_cubicles_open_d", OPEN_ROOMS,
                                              quick_iterations=OPEN_ROOMS_QUICK)


def rrt_star_against_d_ompl(name, scene, on_omplapp=False, quick_iterations=QUICK_ITERATIONS):
    """Figs. 4, 5 on the paper's stack: OMPL's RRTstar with R-NN (the paper
    counts #R-NN), the same scenes and iterations."""
    def build(mode, scenes):
        nncd_jobs = rrt_star_against_d(name, scene, on_omplapp, quick_iterations)(mode, scenes)
        return [(point, argv + list(OMPL_STACK) + list(OMPLAPP_CHECKER) + ["--connect", "rnn"], log, "ompl_RRTstar",
                 est)
                for point, argv, log, _, est in nncd_jobs]
    return build


rrt_star_cubicles_d_ompl = rrt_star_against_d_ompl("rrt_star_cubicles_d_ompl", CUBICLES, on_omplapp=True)
rrt_star_cubicles_open_d_ompl = rrt_star_against_d_ompl("rrt_star_cubicles_open_d_ompl", OPEN_ROOMS,
                                                        quick_iterations=OPEN_ROOMS_QUICK)


def sprm_star_hypercube(mode, scenes):
    # Fig. 6a (R-NN) and 6b (K-NN): sPRM* on the d-dimensional hypercube with
    # a centred obstacle of measure mu, n = 5000 vertices (samples drawn:
    # n / (1 - mu), so that n of them are valid in expectation).
    if mode == "quick":
        ds, n = [2, 4, 6, 8, 10, 12, 16, 20], 5000
    else:
        ds, n = [2, 4, 6, 8, 10, 12, 14, 16, 20, 24, 28, 32], 5000
    out = []
    for connect in ("rnn", "knn"):
        for mu in (0.0, 0.25, 0.5):
            for d in ds:
                scenario = f"hypercube:d={d},mu={mu:g}"
                samples = round(n / (1 - mu))
                est = (samples / 5000) ** 2 * (0.3 + 0.1 * d if connect == "rnn" else 0.2)
                out.append(({"connect": connect, "mu": mu, "d": d, "n": n},
                            plan("sprm_star", scenario, samples, "--connect", connect, *PAPER_BATCH),
                            f"sprm_star_hypercube {scenario} n={n}", f"nncd_sprm_star_{connect}", est))
    return out


def sprm_star_hypercube_ompl(mode, scenes):
    # Figs. 6a and 6b on the paper's stack: OMPL's PRMstar until n valid
    # milestones besides start and goal, the roadmap nncd's sPRM* builds
    # from n / (1 - mu) samples. K-NN is PRMstar's own; R-NN is nncd's rule
    # at Eq. 1's radius as its connection strategy (PRMstar has none).
    out = []
    for point, argv, log, _, est in sprm_star_hypercube(mode, scenes):
        argv = list(argv)
        argv[argv.index("--n") + 1] = str(point["n"])
        i = argv.index("--neighborhoods")
        del argv[i:i + 2]
        out.append((point, argv + list(OMPL_STACK), log.replace("sprm_star_hypercube", "sprm_star_hypercube_ompl"),
                    f"ompl_PRMstar_{point['connect']}", est * (2 if point["connect"] == "rnn" else 1)))
    return out


def lbt_rrt_polygons(mode, scenes):
    # Fig. 7, Table 4: LBT-RRT (epsilon 0.4) with 8 robots among a growing
    # number of random polygons, two random sequences (the scenario's seed).
    # Our polygons leave less room than OMPL.app's: with 8 robots the tree
    # stops growing past ~10 polygons, so the quick sequence stops there.
    counts = [0, 1, 2, 3, 4, 6, 8, 12] if mode == "quick" else [0, 1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 50]
    n = 4000
    out = []
    for sequence in (1, 2):
        for polygons in counts:
            scenario = f"random_polygons:robots=8,polygons={polygons},seed={sequence}"
            out.append(({"sequence": sequence, "polygons": polygons, "N": n}, plan("lbt_rrt", scenario, n),
                        f"lbt_rrt_polygons {scenario} N={n}", "nncd_lbt_rrt", n / 4000 * 1.5))
    return out


def rrt_star_cubicles_res(mode, scenes):
    # Fig. 8, Table 5: RRT* on cubicles against the LP resolution RES, the
    # robot inflated so that motions checked at RES stay collision free.
    # The paper sweeps RES = 1%, 2%, 4% of OMPL.app's extent; we add two
    # finer doublings. One robot in its section at OMPL.app's scale (a
    # section ~330 units across, a robot of radius ~21). Each checked state
    # is inflated by what the robot sweeps on its own motion
    # (local/motion_sweep.hpp): one margin for every motion at the spacing's
    # worst case (--inflation uniform, 7.9 units at 4%) leaves the tree at a
    # hundred vertices there, unsolved.
    # Quick: N = 5,000; the paper's 25K in full.
    n = 5000 if mode == "quick" else 25000
    res = [0.0025, 0.005, 0.01, 0.02, 0.04]
    scene = scenes.one_robot(CUBICLES + "robots=1")
    return [({"res": r, "N": n}, plan("rrt_star", scene, n, "--res", r, "--inflate"),
             f"rrt_star_cubicles_res res={r} N={n}", "nncd_rrt_star", n / 1e4 * 15 * 0.0025 / r) for r in res]


def lbt_rrt_polygons_ompl(mode, scenes):
    # Fig. 7 on the paper's stack: OMPL's LBTRRT (K-NN, its only scheme).
    return [(point, argv + list(OMPL_STACK) + list(OMPLAPP_CHECKER) + ["--connect", "knn"],
             log.replace("lbt_rrt_polygons", "lbt_rrt_polygons_ompl"), "ompl_LBTRRT", est)
            for point, argv, log, _, est in lbt_rrt_polygons(mode, scenes)]


def rrt_star_cubicles_res_ompl(mode, scenes):
    # Fig. 8 on the paper's stack: OMPL's RRTstar (R-NN) and its motion
    # validator at RES, the same per-motion margins, so nncd's fcl checker
    # underneath (FCL as OMPL.app calls it has no margins).
    return [(point, argv + list(OMPL_STACK) + ["--connect", "rnn"],
             log.replace("rrt_star_cubicles_res", "rrt_star_cubicles_res_ompl"), "ompl_RRTstar", est)
            for point, argv, log, _, est in rrt_star_cubicles_res(mode, scenes)]


def lazy_cost_ns(mode):
    """The sample counts of Fig. 9b's runs."""
    return [250, 500, 1000, 2000, 4000, 8000, 16000] + ([] if mode == "quick" else [32000])


def lazy_sprm_star_cost(mode, scenes):
    # Fig. 9b: Lazy-sPRM*'s solution cost against time, R-NN with and without
    # the Sec. 5.3 heuristic and K-NN, on cubicles at OMPL.app's scale (the
    # paper's scene; bounded by the whole floor, as OMPL.app's robot is by its
    # world) and on random_polygons with 2 robots (R2^2 x SO2^2). On both the
    # heuristic's projected radius exceeds r_n at these n.
    ns = lazy_cost_ns(mode)
    out = []
    for scenario in (scenes.one_robot("cubicles:robots=1,scale=25"), "random_polygons:robots=2,polygons=20"):
        for connect in ("rnn", "rnn-heuristic", "knn"):
            for n in ns:
                out.append(({"scenario": scene_label(scenario), "connect": connect, "n": n},
                            plan("lazy_sprm_star", scenario, n, "--connect", connect, *PAPER_BATCH),
                            f"lazy_sprm_star_cost {scene_label(scenario)} n={n}", f"nncd_lazy_sprm_star_{connect}",
                            n / 4000 * 2))
    return out


def lazy_sprm_star_cost_eta(mode, scenes):
    # Fig. 9b, why the heuristic's speed-up depends on Eq. 1's constant: R-NN
    # with the heuristic on cubicles at eta = 1.5 and 2 (eta = 1 and K-NN are
    # in lazy_sprm_star_cost). At eta = 1 its projected radius gives fewer
    # neighbours per vertex than k_n; a larger eta buys the denser roadmap,
    # and the shorter route, at the same n.
    ns = [n for n in lazy_cost_ns(mode) if n >= 1000]  # below, no scheme solves
    scenario = scenes.one_robot("cubicles:robots=1,scale=25")
    return [({"scenario": scene_label(scenario), "connect": "rnn-heuristic", "eta": eta, "n": n},
             plan("lazy_sprm_star", scenario, n, "--connect", "rnn-heuristic", "--eta", eta, *PAPER_BATCH),
             f"lazy_sprm_star_cost_eta {scene_label(scenario)} eta={eta} n={n}", "nncd_lazy_sprm_star_rnn-heuristic",
             n / 4000 * 2 * eta ** 3) for eta in (1.5, 2.0) for n in ns]


def lazy_sprm_star_cost_ompl(mode, scenes):
    # Fig. 9b on the paper's stack: OMPL's LazyPRMstar until n milestones
    # besides start and goal (it checks none when it adds them), K-NN its
    # own, R-NN with and without the heuristic nncd's rule as its connection
    # strategy, FCL as OMPL.app calls it underneath.
    out = []
    for point, argv, log, _, est in lazy_sprm_star_cost(mode, scenes):
        argv = list(argv)
        i = argv.index("--neighborhoods")
        del argv[i:i + 2]
        out.append((point, argv + list(OMPL_STACK) + list(OMPLAPP_CHECKER),
                    log.replace("lazy_sprm_star_cost", "lazy_sprm_star_cost_ompl"),
                    f"ompl_LazyPRMstar_{point['connect']}", est * 3))
    return out


def nn_backends(mode, scenes):
    # Beyond the paper: the whole planner's time and chi against the NN
    # structure, the paper's closing claim that a better NN structure pays.
    quick = mode == "quick"
    cases = [
        ("sprm_star", "hypercube:d=8,mu=0.25", 5000, ["linear", "kd_tree", "gnat", "cgal_kd"]),
        ("lazy_sprm_star", "grid3d:cells=2", 20000 if quick else 80000, ["linear", "kd_tree", "gnat", "cgal_kd"]),
        ("rrt_star", "cubicles:robots=1", 10000 if quick else 25000, ["linear", "kd_tree", "gnat", "cgal_kd"]),
    ]
    out = []
    for planner, scenario, n, backends in cases:
        for nn in backends:
            out.append(({"planner": planner, "scenario": scenario, "n": n, "nn": nn},
                        plan(planner, scenario, n, "--nn", nn),
                        f"nn_backends {planner} {scenario} n={n}", f"nncd_{planner}_{nn}", n / 5000))
    return out


EXPERIMENTS = [
    Experiment("mplb_grid3d", "Fig. 1, Fig. 3, Table 2", mplb_grid3d),
    Experiment("rrt_star_cubicles_d", "Fig. 4, Fig. 5, Table 3", rrt_star_cubicles_d),
    Experiment("rrt_star_cubicles_open_d", "Fig. 4, Fig. 5, Table 3 (open rooms)", rrt_star_cubicles_open_d),
    # 3 runs per point in quick mode: R-NN at d = 20 reports ~n^2 / 4 pairs.
    Experiment("sprm_star_hypercube", "Fig. 6a, Fig. 6b", sprm_star_hypercube, {"quick": 3, "full": 50}),
    Experiment("lbt_rrt_polygons", "Fig. 7, Table 4", lbt_rrt_polygons),
    Experiment("rrt_star_cubicles_res", "Fig. 8, Table 5", rrt_star_cubicles_res),
    Experiment("lazy_sprm_star_cost", "Fig. 9b", lazy_sprm_star_cost),
    Experiment("lazy_sprm_star_cost_eta", "Fig. 9b (Eq. 1's constant)", lazy_sprm_star_cost_eta),
    # The paper's stack (OMPL's planners), beside nncd's: fewer runs per point.
    Experiment("rrt_star_cubicles_d_ompl", "Fig. 4, Fig. 5 on OMPL's RRTstar", rrt_star_cubicles_d_ompl,
               {"quick": 3, "full": 20}),
    Experiment("rrt_star_cubicles_open_d_ompl", "Fig. 4, Fig. 5 (open rooms) on OMPL's RRTstar",
               rrt_star_cubicles_open_d_ompl,
               {"quick": 3, "full": 20}),
    Experiment("sprm_star_hypercube_ompl", "Figs. 6a, 6b on OMPL's PRMstar", sprm_star_hypercube_ompl,
               {"quick": 3, "full": 20}),
    Experiment("lbt_rrt_polygons_ompl", "Fig. 7 on OMPL's LBTRRT", lbt_rrt_polygons_ompl, {"quick": 3, "full": 20}),
    Experiment("rrt_star_cubicles_res_ompl", "Fig. 8 on OMPL's RRTstar", rrt_star_cubicles_res_ompl,
               {"quick": 3, "full": 20}),
    Experiment("lazy_sprm_star_cost_ompl", "Fig. 9b on OMPL's LazyPRMstar", lazy_sprm_star_cost_ompl,
               {"quick": 2, "full": 20}),
    Experiment("nn_backends", "beyond the paper: NN backends", nn_backends),
]


TINY_N = 300  # "tiny": quick's first and last points per experiment, --n capped, 2 runs


def tiny(points):
    out = []
    for point, argv, log_experiment, log_planner, est in points[:1] + points[1:][-1:]:
        argv = list(argv)
        i = argv.index("--n") + 1
        argv[i] = str(min(int(argv[i]), TINY_N))
        out.append((point, argv, log_experiment, log_planner, est * int(argv[i]) / 1e4))
    return out


def enumerate_jobs(mode, seeds=None, only=None, omplapp=None):
    """Every job of the study, in index order (deterministic)."""
    scenes = Scenes(omplapp)
    jobs = []
    for exp in EXPERIMENTS:
        if only and exp.name not in only:
            continue
        count = seeds if seeds is not None else exp.seeds.get(mode, 2)
        points = tiny(exp.build("quick", scenes)) if mode == "tiny" else exp.build(mode, scenes)
        for point, argv, log_experiment, log_planner, est in points:
            for seed in range(1, count + 1):
                jobs.append(Job(exp.name, point, seed, argv + ["--seed", str(seed)], log_experiment, log_planner,
                                est))
    for i, job in enumerate(jobs):
        job.index = i
        job.id = f"{job.experiment}/{point_key(job.point)}/seed={job.seed}"
    return jobs


# The flags of `nncd plan` that name a registered component, and the kind of
# `nncd list --json` that holds the names.
REGISTRY_FLAGS = {"--planner": "planners", "--nn": "nn_backends", "--connect": "connections",
                  "--checker": "checkers", "--scenario": "scenarios"}


def unregistered_names(registry, jobs):
    """Every "flag name" of the jobs that the binary's registry does not hold."""
    known = {flag: {e["name"] for e in registry[kind]} for flag, kind in REGISTRY_FLAGS.items()}
    bad = set()
    for job in jobs:
        for flag, value in zip(job.argv, job.argv[1:]):
            if flag in known and value.split(":")[0] not in known[flag]:
                bad.add(f"{flag} {value}")
    return sorted(bad)


def read_registry(nncd):
    """The binary's components, as `nncd list --json` prints them."""
    res = subprocess.run([nncd, "list", "--json"], capture_output=True, text=True)
    if res.returncode != 0:
        raise SystemExit(f"study: '{nncd} list --json' failed: {res.stderr.strip()}")
    return json.loads(res.stdout)


def manifest(jobs):
    text = json.dumps([[j.id, j.argv] for j in jobs], separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


# --- the machine and the build ------------------------------------------------

def machine_info():
    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    try:
        load = os.getloadavg()[0]
    except OSError:
        load = None
    return {"host": platform.node(), "cpu": cpu, "cores": os.cpu_count(), "kernel": platform.release(),
            "load_at_start": load}


def file_sha256(path):
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def build_info(nncd):
    # The binary's digest tells a resumed run whether its finished jobs came
    # from the same program (a commit string does not: a dirty tree).
    info = {"nncd": os.path.abspath(nncd), "nncd_sha256": file_sha256(nncd)}
    try:
        info["commit"] = subprocess.run(["git", "-C", ROOT, "describe", "--always", "--dirty"], capture_output=True,
                                        text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        info["commit"] = "unknown"
    cache = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(nncd))), "CMakeCache.txt")
    try:
        with open(cache) as f:
            for line in f:
                for key in ("CMAKE_BUILD_TYPE", "CMAKE_CXX_COMPILER", "CMAKE_CXX_FLAGS_RELEASE"):
                    if line.startswith(key + ":"):
                        info[key] = line.split("=", 1)[1].strip()
    except OSError:
        pass
    return info


# --- running ------------------------------------------------------------------

def fmt_time(seconds):
    seconds = int(round(seconds))
    return f"{seconds // 60}m{seconds % 60:02d}s"


class ProgressBar:
    """Jobs done, elapsed and time left on stderr. The time left weighs the
    remaining jobs by their cost estimates, calibrated by the jobs done."""

    def __init__(self, jobs, stream=sys.stderr):
        self.total = len(jobs)
        self.est_total = sum(j.est_s for j in jobs) or 1.0
        self.est_done = 0.0
        self.done = self.failed = 0
        self.start = time.monotonic()
        self.stream = stream
        self.tty = stream.isatty()
        self.last_line = 0.0
        self.lock = threading.Lock()

    def update(self, job, ok):
        with self.lock:
            self.done += 1
            self.failed += 0 if ok else 1
            self.est_done += job.est_s
            elapsed = time.monotonic() - self.start
            left = elapsed * (self.est_total - self.est_done) / max(self.est_done, 1e-9)
            width = 30
            filled = int(width * self.done / max(self.total, 1))
            line = (f"study [{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total} jobs"
                    f"{f', {self.failed} failed' if self.failed else ''}, {fmt_time(elapsed)} elapsed,"
                    f" ~{fmt_time(left)} left ({job.experiment})")
            if self.tty:
                self.stream.write("\r" + line.ljust(110))
                if self.done == self.total:
                    self.stream.write("\n")
            elif self.done == self.total or time.monotonic() - self.last_line > 15:
                self.stream.write(line + "\n")
                self.last_line = time.monotonic()
            self.stream.flush()


def run_job(nncd, job, timeout):
    t0 = time.monotonic()
    try:
        proc = subprocess.run([nncd, *job.argv], capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"job": job.record(), "wall_s": time.monotonic() - t0, "error": f"timed out after {timeout:.0f} s"}
    wall = time.monotonic() - t0
    if proc.returncode != 0:
        message = proc.stderr.strip().splitlines()[-1:] or [f"exit {proc.returncode}"]
        return {"job": job.record(), "wall_s": wall, "error": message[0]}
    try:
        result = json.loads(proc.stdout)
    except json.JSONDecodeError as e:
        return {"job": job.record(), "wall_s": wall, "error": f"nncd printed no JSON object: {e}"}
    return {"job": job.record(), "wall_s": wall, "result": result}


def resume_records(path, header, wanted):
    """The finished jobs of an earlier run of the same command into `path`:
    (lines to keep, a note for stderr). Kept only when that run was the same
    study, shard and binary; a torn last line (the run was killed while
    writing it) is dropped, and so is any line that is not a job of `wanted`."""
    if not os.path.exists(path):
        return [], None
    with open(path, "rb") as f:
        data = f.read().decode("utf-8", errors="replace")
    lines = data.split("\n")
    torn = lines.pop() if lines else ""  # text after the last newline: a line cut short
    try:
        old = json.loads(lines[0]) if lines else None
    except json.JSONDecodeError:
        old = None
    if not isinstance(old, dict) or "nncd_study" not in old:
        return [], f"{path} has no study header: starting over"
    for key, what in (("manifest", "study"), ("mode", "mode"), ("shard", "shard")):
        if old.get(key) != header[key]:
            return [], f"{path} is another {what} ({key} {old.get(key)} here, {header[key]} now): starting over"
    if (old.get("build") or {}).get("nncd_sha256") != header["build"]["nncd_sha256"]:
        return [], f"{path} was written by another nncd binary: starting over"
    kept, seen, dropped = [], set(), 1 if torn.strip() else 0
    for number, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
            index = record["job"]["index"]
        except (json.JSONDecodeError, KeyError, TypeError):
            dropped += 1
            print(f"study: {path}:{number}: not a job record; dropped", file=sys.stderr)
            continue
        if index in wanted and index not in seen:
            seen.add(index)
            kept.append(line)
    note = f"resuming {path}: {len(kept)} finished job(s) kept"
    return kept, note + (f", {dropped} torn or unreadable line(s) dropped" if dropped else "")


def parse_shard(text):
    try:
        i, n = (int(x) for x in text.split("/"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"--shard: expected i/N with integers 0 <= i < N, got '{text}'")
    if n < 1 or not 0 <= i < n:
        raise argparse.ArgumentTypeError(f"--shard: expected 0 <= i < N, got '{text}'")
    return i, n


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    size = ap.add_mutually_exclusive_group()
    size.add_argument("--full", action="store_true", help="the paper's sizes and 50 runs per point")
    size.add_argument("--tiny", action="store_true",
                      help=f"first and last points per experiment, n <= {TINY_N}, 2 runs (seconds: for tests)")
    ap.add_argument("--seeds", type=int, help="runs per point (default: 5 quick, 3 for the hypercube; 50 full)")
    ap.add_argument("--only", help="comma-separated experiments (default: all)")
    ap.add_argument("--jobs", type=int, default=1, help="jobs run at once (default 1)")
    ap.add_argument("--shard", type=parse_shard, default=(0, 1), help="i/N: run the jobs with index %% N == i")
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "study"), help="output directory")
    ap.add_argument("--nncd", default=os.path.join(ROOT, "build", "bin", "nncd"), help="the nncd binary")
    ap.add_argument("--timeout-factor", type=float, default=30.0,
                    help="a job is killed after 60 s + this x its cost estimate")
    ap.add_argument("--fresh", action="store_true",
                    help="run every job again (default: keep the finished jobs that an interrupted run of the same "
                         "command, binary and shard left in the output file)")
    ap.add_argument("--list", action="store_true", help="print the jobs (index, id, argv) and exit")
    ap.add_argument("--omplapp", default=os.environ.get("NNCD_OMPLAPP") or None,
                    help="OMPL.app's resources/ folder: the single-robot experiments run on its 3D/cubicles.cfg "
                         "(default: $NNCD_OMPLAPP; without it, nncd's own scenes)")
    args = ap.parse_args(argv)

    names = [e.name for e in EXPERIMENTS]
    only = None
    if args.only:
        only = args.only.split(",")
        unknown = [x for x in only if x not in names]
        if unknown:
            ap.error(f"--only: unknown experiment(s) {', '.join(unknown)}; known: {', '.join(names)}")
    if args.seeds is not None and args.seeds < 1:
        ap.error("--seeds: expected a positive integer")
    if args.jobs < 1:
        ap.error("--jobs: expected a positive integer")
    mode = "full" if args.full else "tiny" if args.tiny else "quick"
    jobs = enumerate_jobs(mode, args.seeds, only, args.omplapp)
    index, count = args.shard
    mine = [j for j in jobs if j.index % count == index]

    if args.list:
        for j in mine:
            print(j.index, j.id, " ".join(j.argv), sep="\t")
        return 0
    if not os.access(args.nncd, os.X_OK):
        ap.error(f"--nncd: '{args.nncd}' is not an executable (build the release preset first)")
    unknown = unregistered_names(read_registry(args.nncd), mine)
    if unknown:
        ap.error(f"{args.nncd} has no component named by: {', '.join(unknown)} (see `nncd list`)")

    os.makedirs(args.out, exist_ok=True)
    name = "runs.jsonl" if count == 1 else f"runs.shard-{index}-of-{count}.jsonl"
    path = os.path.join(args.out, name)
    header = {"nncd_study": STUDY_FORMAT, "mode": mode if args.seeds is None else f"{mode},seeds={args.seeds}",
              "manifest": manifest(jobs), "jobs_total": len(jobs), "shard": {"index": index, "count": count},
              "jobs_parallel": args.jobs, "experiments": only or names, "machine": machine_info(),
              "build": build_info(args.nncd), "started": datetime.datetime.now().astimezone().isoformat()}
    if args.omplapp:
        header["omplapp"] = os.path.abspath(args.omplapp)
    if only:
        header["mode"] += ",only=" + ",".join(only)
    kept, note = ([], None) if args.fresh else resume_records(path, header, {j.index for j in mine})
    if note:
        print(f"study: {note}", file=sys.stderr)
    done = {json.loads(line)["job"]["index"] for line in kept}
    if kept:
        header["resumed"] = {"jobs_kept": len(kept)}
    todo = [j for j in mine if j.index not in done]
    print(f"study: {len(todo)} of {len(jobs)} jobs to run ({mode}, shard {index}/{count}, {args.jobs} at a time) "
          f"-> {path}", file=sys.stderr)
    # The kept jobs are rewritten to a new file that replaces the old at
    # once: a kill at any moment leaves either file whole (but a torn last
    # line, which the next resume drops).
    partial = path + ".partial"
    with open(partial, "w") as out:
        out.write(json.dumps(header) + "\n")
        for line in kept:
            out.write(line + "\n")
        out.flush()
        os.fsync(out.fileno())
    os.replace(partial, path)
    bar = ProgressBar(todo)
    failures = []
    with open(path, "a") as out:
        write_lock = threading.Lock()

        def one(job):
            record = run_job(args.nncd, job, 60 + args.timeout_factor * job.est_s)
            with write_lock:
                out.write(json.dumps(record) + "\n")
                out.flush()
                if "error" in record:
                    failures.append(f"{job.id}: {record['error']}")
            bar.update(job, "error" not in record)

        with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
            for future in [pool.submit(one, j) for j in todo]:
                future.result()
    for line in failures[:20]:
        print(f"study: FAILED {line}", file=sys.stderr)
    print(f"study: wrote {path} ({len(mine)} jobs, {len(todo)} run now, {len(failures)} failed) in {fmt_time(time.monotonic() - bar.start)}",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
