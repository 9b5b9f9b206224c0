#!/usr/bin/python3
"""tools/report.py builds the whole report from a tiny study run.

  tests/test_report.py [--nncd PATH]

Checks that every figure exists as PNG and SVG, that the Markdown names every
figure and table of the paper and prints no NaN, that the output is the same
byte for byte when built twice, and that a malformed runs file is refused with
its name and line. tests/data/study_tiny.jsonl is a few jobs per experiment cut
from real quick runs (the Fig. 8 jobs are failures: the binary predated
--inflate), so the report's handling of failed jobs is exercised too; its
OMPL-stack jobs (`nncd plan --stack ompl`) were run at four of those points
of Figs. 6a, 6b and 7 each, and at three n per scene and scheme of Fig. 9b.
"""

import argparse
import filecmp
import os
import re
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
REPORT = os.path.join(ROOT, "tools", "report.py")
DATA = os.path.join(HERE, "data")
NNCD = os.path.join(ROOT, "build", "bin", "nncd")

FIGURES = ["fig1_mplb_breakdown", "fig3_mplb_chi", "fig4_rrt_star_chi_d", "fig5_rrt_star_breakdown_d",
           "fig4_rrt_star_chi_d_open", "fig5_rrt_star_breakdown_d_open",
           "fig6a_sprm_star_rnn", "fig6b_sprm_star_knn", "fig7_lbt_rrt_chi_m", "fig8_rrt_star_chi_res",
           "fig9b_lazy_sprm_star_cost", "beyond_nn_backends", "stacks_sprm_star_hypercube_ompl_rnn",
           "stacks_sprm_star_hypercube_ompl_knn", "stacks_lbt_rrt_polygons_ompl"]
HEADINGS = ["Fig. 1", "Fig. 3", "Table 2", "Fig. 4", "Fig. 5", "Table 3", "Fig. 6a", "Fig. 6b", "Fig. 7",
            "Table 4", "Fig. 8", "Table 5", "Fig. 9b", "NN backend", "Unit-ball volumes", "Machine, build",
            "Both stacks"]


def build(out, runs=os.path.join(DATA, "study_tiny.jsonl")):
    return subprocess.run([sys.executable, REPORT, "--runs", runs, "--radii", os.path.join(DATA, "radii_tiny.json"),
                           "--bench", os.path.join(DATA, "bench_tiny.json"), "--nncd", NNCD, "--out", out],
                          capture_output=True, text=True)


class ReportFromTinyRun(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.out = os.path.join(cls.tmp.name, "a")
        cls.proc = build(cls.out)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def markdown(self):
        with open(os.path.join(self.out, "report.md")) as f:
            return f.read()

    def test_builds(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)

    def test_every_figure_as_png_and_svg(self):
        for name in FIGURES:
            for ext in ("png", "svg"):
                path = os.path.join(self.out, "figures", f"{name}.{ext}")
                self.assertTrue(os.path.getsize(path) > 1000, path)

    def test_markdown_links_every_figure_and_names_every_heading(self):
        text = self.markdown()
        for name in FIGURES:
            self.assertIn(f"(figures/{name}.png)", text)
            self.assertIn(f"(figures/{name}.svg)", text)
        for heading in HEADINGS:
            self.assertIn(heading, text)
        self.assertGreaterEqual(text.count("**Paper vs nncd"), 10)

    def test_no_nan_or_inf(self):
        text = self.markdown()
        self.assertIsNone(re.search(r"\b(nan|NaN|inf)\b", text))

    def test_failed_jobs_are_counted(self):
        self.assertRegex(self.markdown(), r"\*\*\d+ failed job\(s\)\*\*")

    def test_deterministic(self):
        again = os.path.join(self.tmp.name, "b")
        self.assertEqual(build(again).returncode, 0)
        names = ["report.md"] + [f"figures/{n}.{e}" for n in FIGURES for e in ("png", "svg")]
        _, mismatch, errors = filecmp.cmpfiles(self.out, again, names, shallow=False)
        self.assertEqual((mismatch, errors), ([], []))

    def test_merged_shards_of_two_machines_are_both_listed(self):
        import json
        with open(os.path.join(DATA, "study_tiny.jsonl")) as f:
            lines = f.readlines()
        shard = json.loads(lines[0])
        other = json.loads(lines[0])
        other["machine"] = dict(shard["machine"], host="node7", cpu="AMD EPYC 7763", load_at_start=0.5)
        other["build"] = dict(shard["build"], commit="abc1234")
        other["jobs_parallel"] = 1
        merged = {k: shard[k] for k in ("nncd_study", "mode", "manifest", "jobs_total")}
        merged.update({"shard": {"index": 0, "count": 1}, "jobs_missing": 0, "merged_from": [shard, other]})
        path = os.path.join(self.tmp.name, "two_machines.jsonl")
        with open(path, "w") as f:
            f.writelines([json.dumps(merged) + "\n"] + lines[1:])
        out = os.path.join(self.tmp.name, "d")
        proc = build(out, runs=path)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        with open(os.path.join(out, "report.md")) as f:
            text = f.read()
        self.assertIn(f"- Machines (2): {shard['machine']['host']}, {shard['machine']['cpu']}", text)
        self.assertIn("- Machines (2): node7, AMD EPYC 7763", text)
        self.assertIn("Builds (2: the shards differ)", text)
        self.assertIn(f"commit `{shard['build']['commit']}`", text)
        self.assertIn("commit `abc1234`", text)
        self.assertIn("Jobs run at once: 1, 2", text)
        self.assertNotIn("Machine: ?", text)

    def test_malformed_runs_file_names_file_and_line(self):
        bad = os.path.join(self.tmp.name, "bad.jsonl")
        with open(os.path.join(DATA, "study_tiny.jsonl")) as f:
            head = [next(f), next(f)]
        with open(bad, "w") as f:
            f.writelines(head + ["{not json\n"])
        proc = build(os.path.join(self.tmp.name, "c"), runs=bad)
        self.assertEqual(proc.returncode, 2)
        self.assertIn(f"{bad}:3:", proc.stderr)


class BothStacksSection(unittest.TestCase):
    """The stacks section decides, from synthetic runs, each stack's verdict and
    whether a difference is the algorithm's or the primitives' constants'."""

    @staticmethod
    def run_record(exp, d, seed, chi, cd_calls, cd_s, nn_calls, nn_s):
        counts = {"nn": 0, "knn": nn_calls, "rnn": 0, "ap": 0, "cd": cd_calls}
        time_s = {"nn": 0.0, "knn": nn_s, "rnn": 0.0, "ap": 0.0, "cd": cd_s, "total": cd_s + nn_s}
        return {"job": {"experiment": exp, "point": {"connect": "knn", "mu": 0.25, "d": d, "n": 100}, "seed": seed},
                "result": {"chi": chi, "counts": counts, "time_s": time_s, "scenario": f"hypercube:d={d},mu=0.25",
                           "checker": "omplapp_fcl" if exp.endswith("_ompl") else "fcl"}}

    def section(self, ompl_work, ompl_cost):
        sys.path.insert(0, os.path.join(ROOT, "tools"))
        from nncd_report.plots import Figures
        from nncd_report.runs import Study
        from nncd_report.sections.stacks import pair_section, trend_judge
        records = []
        for d in (2, 4, 8, 16):
            for seed in (1, 2):
                # nncd's chi falls with d, OMPL's rises, as the paper's Fig. 6b.
                records.append(self.run_record("sprm_star_hypercube", d, seed, 10.0 / d, 1000, 1.0, 100, 1.0))
                records.append(self.run_record("sprm_star_hypercube_ompl", d, seed, float(d), int(1000 * ompl_work),
                                               ompl_cost, 100, 1.0))
        with tempfile.TemporaryDirectory() as tmp:
            body, verdicts = pair_section(Study({}, records), Figures(tmp), "sprm_star_hypercube_ompl",
                                          "sprm_star_hypercube", "Fig. 6b", "d", "d", "mu", {"connect": "knn"},
                                          "PRMstar", trend_judge(1))
        return "\n".join(b for b in body if b), verdicts

    def test_fig5_agrees_where_nn_share_rises_past_a_half(self):
        sys.path.insert(0, os.path.join(ROOT, "tools"))
        from nncd_report.plots import Figures
        from nncd_report.runs import Study
        from nncd_report.sections.stacks import pair_section, share_judge
        records = []
        for d, nncd_nn_s, ompl_nn_s in ((2, 0.5, 0.2), (4, 1.0, 0.3), (8, 2.0, 0.5), (16, 4.0, 0.6)):
            for seed in (1, 2):
                records.append(self.run_record("sprm_star_hypercube", d, seed, 1.0, 1000, 1.0, 100, nncd_nn_s))
                records.append(self.run_record("sprm_star_hypercube_ompl", d, seed, 1.0, 1000, 1.0, 100, ompl_nn_s))
        with tempfile.TemporaryDirectory() as tmp:
            body, verdicts = pair_section(Study({}, records), Figures(tmp), "sprm_star_hypercube_ompl",
                                          "sprm_star_hypercube", "Fig. 5", "d", "d", "mu", {"connect": "knn"},
                                          "PRMstar", share_judge(1))
            figure = os.path.join(tmp, "figures", "stacks_sprm_star_hypercube_ompl_knn_nn_share.png")
            self.assertTrue(os.path.exists(figure))
        text = "\n".join(b for b in body if b)
        # nncd: 1/3 -> 4/5 of the run; OMPL: 1/6 -> 3/8, rising but never most of it.
        self.assertEqual(verdicts, {"nncd": "**Agrees.**", "OMPL": "**Differs.**"})
        self.assertIn("nncd, mu = 0.25: NN's share of the total rises", text)
        self.assertIn("80% at d = 16", text)

    def test_fig5_is_judged_at_the_largest_group_only(self):
        sys.path.insert(0, os.path.join(ROOT, "tools"))
        from nncd_report.plots import Figures
        from nncd_report.runs import Study
        from nncd_report.sections.stacks import pair_section, share_judge

        def verdicts_for(largest_nn_s):
            records = []
            # mu = 0.25: NN's share rises but stays below a half; mu = 0.5 (the largest group): NN ends
            # at largest_nn_s of 1 s of CD.
            for d, small, large in ((2, 0.1, 0.2), (4, 0.2, 0.5), (8, 0.3, largest_nn_s)):
                for seed in (1, 2):
                    for exp in ("sprm_star_hypercube", "sprm_star_hypercube_ompl"):
                        for mu, nn_s in ((0.25, small), (0.5, large)):
                            r = self.run_record(exp, d, seed, 1.0, 1000, 1.0, 100, nn_s)
                            r["job"]["point"]["mu"] = mu
                            records.append(r)
            with tempfile.TemporaryDirectory() as tmp:
                body, verdicts = pair_section(Study({}, records), Figures(tmp), "sprm_star_hypercube_ompl",
                                              "sprm_star_hypercube", "Fig. 5", "d", "d", "mu", {"connect": "knn"},
                                              "PRMstar", share_judge(1))
            return "\n".join(b for b in body if b), verdicts

        text, verdicts = verdicts_for(3.0)  # 3/4 of the run at the largest mu and d
        self.assertEqual(verdicts, {"nncd": "**Agrees.**", "OMPL": "**Agrees.**"})
        self.assertIn("23% at d = 8 (not judged: the paper's figure is one mu, judged at the largest)", text)
        _, verdicts = verdicts_for(0.6)  # rises, but 3/8 of the run
        self.assertEqual(verdicts, {"nncd": "**Differs.**", "OMPL": "**Differs.**"})

    def test_fig6a_agrees_where_the_peak_is_inside_the_range(self):
        sys.path.insert(0, os.path.join(ROOT, "tools"))
        from nncd_report.plots import Figures
        from nncd_report.runs import Study
        from nncd_report.sections.stacks import pair_section, peak_judge
        records = []
        for d, nncd_chi, ompl_chi in ((2, 9.0, 1.0), (4, 5.0, 3.0), (8, 3.0, 2.0), (16, 2.0, 2.0)):
            for seed in (1, 2):
                for exp, value in (("sprm_star_hypercube", nncd_chi), ("sprm_star_hypercube_ompl", ompl_chi)):
                    r = self.run_record(exp, d, seed, value, 1000, 1.0, 100, 1.0)
                    r["job"]["point"]["connect"] = "rnn"
                    records.append(r)
                # a K-NN run of OMPL's with its peak inside: filtered out of the R-NN pair
                r = self.run_record("sprm_star_hypercube_ompl", d, seed, 9.0 if d == 2 else 1.0, 1000, 1.0, 100, 1.0)
                records.append(r)
        with tempfile.TemporaryDirectory() as tmp:
            body, verdicts = pair_section(Study({}, records), Figures(tmp), "sprm_star_hypercube_ompl",
                                          "sprm_star_hypercube", "Fig. 6a", "d", "d", "mu", {"connect": "rnn"},
                                          "PRMstar", peak_judge)
        text = "\n".join(b for b in body if b)
        self.assertEqual(verdicts, {"nncd": "**Differs.**", "OMPL": "**Agrees.**"})
        self.assertIn("nncd, mu = 0.25: peak chi 9 at d = 2 (at an end of the range)", text)
        self.assertIn("OMPL, mu = 0.25: peak chi 3 at d = 4 (inside the range)", text)
        self.assertIn("The paper: chi first rises with d, then converges", text)

    def test_verdict_per_stack(self):
        text, verdicts = self.section(1.0, 3.0)
        self.assertEqual(verdicts["nncd"], "**Differs.**")
        self.assertEqual(verdicts["OMPL"], "**Agrees.**")
        self.assertIn("nncd, mu = 0.25: chi falls", text)
        self.assertIn("OMPL, mu = 0.25: chi rises", text)

    def test_names_each_stacks_checker(self):
        text, _ = self.section(1.0, 3.0)
        self.assertIn("Checker underneath: `omplapp_fcl` on OMPL's stack, `fcl` on nncd's.", text)

    def test_same_work_other_cost_is_the_constants(self):
        text, _ = self.section(1.0, 3.0)
        self.assertIn("comes from the primitives' constants", text)

    def test_other_work_same_cost_is_the_algorithm(self):
        text, _ = self.section(3.0, 3.0)  # three times the calls at the same seconds per call
        self.assertIn("comes from the algorithm: different work", text)


class Fig1OnTwoCheckers(unittest.TestCase):
    """Fig. 1 runs on two checkers with the same answers: the verdict names the one where NN's time passes
    CD's, and the why gives the break-even (#CD / #R-NN) and each checker's cost per call."""

    def test_agrees_on_the_checker_where_an_rnn_call_outweighs_the_cd_calls(self):
        sys.path.insert(0, os.path.join(ROOT, "tools"))
        from nncd_report.plots import Figures
        from nncd_report.runs import Study
        from nncd_report.sections.mplb import section_mplb
        records = []
        for samples, vertices in ((1000, 100), (2000, 200), (4000, 400)):
            for checker, cd_s in (("fcl", 4.0), ("box", 0.1)):
                for seed in (1, 2):
                    rnn = 2 * vertices
                    nn_s = 1e-5 * vertices ** 2  # an R-NN call costs 5 us per vertex
                    time_s = {"nn": 0.0, "knn": 0.0, "rnn": nn_s, "ap": 0.0, "cd": cd_s * vertices / 100,
                              "cd_in_lp": 0.8 * cd_s * vertices / 100, "lp": cd_s * vertices / 100, "graph": 0.0,
                              "other": 0.0}
                    time_s["total"] = nn_s + time_s["cd"]
                    counts = {"nn": 0, "knn": 0, "rnn": rnn, "ap": 0, "cd": 40 * rnn, "cd_in_lp": 32 * rnn,
                              "lp": 5 * rnn}
                    records.append({"job": {"experiment": "mplb_grid3d", "seed": seed,
                                            "point": {"samples": samples, "checker": checker}},
                                    "result": {"chi": nn_s / time_s["cd"], "counts": counts, "time_s": time_s,
                                               "vertices": vertices, "solved": True, "cost": 1.0}})
        with tempfile.TemporaryDirectory() as tmp:
            text = section_mplb(Study({}, records), Figures(tmp)).markdown()
            for name in ("fig1_mplb_breakdown", "fig1_mplb_breakdown_box"):
                self.assertTrue(os.path.exists(os.path.join(tmp, "figures", name + ".png")), name)
        self.assertIn("**Agrees with `box`; differs with `fcl`.**", text)
        # At n = 400: fcl's CD call 500 us (16 s over 32,000 calls), an R-NN call 2 ms (1.6 s over 800), worth
        # 4 CD calls: NN 7.7% of the run (LP's own work is a fifth of CD's here); box's CD call 12.5 us, so
        # the R-NN call is worth 160 and NN is 77%.
        self.assertIn("NN takes 7.7% of the run against CD's 77%; an R-NN call costs 2,000 us and a CD call 500 us, "
                      "so an R-NN call is worth 4 CD calls", text)
        self.assertIn("NN takes 77% of the run against CD's 19%; an R-NN call costs 2,000 us and a CD call 12.5 us, "
                      "so an R-NN call is worth 160 CD calls", text)
        self.assertIn("more than #CD / #R-NN CD calls: 40 here, where 80% of the CD calls are inside LP", text)
        self.assertIn("(n = 12,800) 44.7", text)

    def test_points_without_a_checker_are_fcls(self):
        sys.path.insert(0, os.path.join(ROOT, "tools"))
        from nncd_report.runs import Point
        from nncd_report.sections.mplb import checker_of
        self.assertEqual(checker_of(Point({"samples": 1000})), "fcl")
        self.assertEqual(checker_of(Point({"samples": 1000, "checker": "box"})), "box")


class Fig9bOnBothStacks(unittest.TestCase):
    """Fig. 9b's claim per stack: K-NN's time over the heuristic's to 1.28 x the best cost either stack found;
    at least 2x agrees."""

    def test_each_stack_judged_by_its_own_times_to_the_common_level(self):
        sys.path.insert(0, os.path.join(ROOT, "tools"))
        from nncd_report.runs import Study
        from nncd_report.sections.stacks import lazy_pair_section
        # (connect, n, seconds, cost): both stacks reach 1.28 x 100 = 128; nncd's heuristic 4x sooner than its
        # K-NN, OMPL's only 1.1x.
        curves = {"lazy_sprm_star_cost": {"rnn-heuristic": [(1000, 1.0, 120.0), (2000, 2.0, 100.0)],
                                          "knn": [(1000, 2.0, 200.0), (2000, 4.0, 128.0)],
                                          "rnn": [(1000, 0.5, 300.0), (2000, 1.0, 250.0)]},
                  "lazy_sprm_star_cost_ompl": {"rnn-heuristic": [(1000, 3.0, 128.0), (2000, 6.0, 110.0)],
                                               "knn": [(1000, 3.3, 128.0), (2000, 6.6, 105.0)],
                                               "rnn": [(1000, 1.0, 400.0), (2000, 2.0, 300.0)]}}
        records = []
        for exp, schemes in curves.items():
            for connect, points in schemes.items():
                for n, seconds, cost in points:
                    for seed in (1, 2):
                        records.append({"job": {"experiment": exp, "point": {"scenario": "s", "connect": connect,
                                                                              "n": n}, "seed": seed},
                                        "result": {"cost": cost, "solved": True, "time_s": {"total": seconds},
                                                   "edges": 10 * n, "vertices": n, "scenario": "s",
                                                   "checker": "fcl"}})
        body, verdicts = lazy_pair_section(Study({}, records), "lazy_sprm_star_cost_ompl", "lazy_sprm_star_cost",
                                           "Fig. 9b", "LazyPRMstar")
        text = "\n".join(b for b in body if b)
        self.assertEqual(verdicts, {"nncd": "**Agrees.**", "OMPL": "**Differs.**"})
        self.assertIn("nncd on `s`: K-NN / heuristic 4 at the paper's level", text)
        self.assertIn("OMPL on `s`: K-NN / heuristic 1.1 at the paper's level", text)


class ResSection(unittest.TestCase):
    """Table 5 names the per-motion margins and sets our checks per LP call
    beside the paper's at its RES values."""

    def test_per_motion_margins_and_checks_per_lp(self):
        sys.path.insert(0, os.path.join(ROOT, "tools"))
        from nncd_report.plots import Figures
        from nncd_report.runs import Study
        from nncd_report.sections.res import section_res
        records = []
        for res, per_lp in ((0.01, 20.0), (0.02, 10.0), (0.04, 5.0)):
            for seed in (1, 2):
                counts = {"nn": 100, "rnn": 10, "cd": 100, "lp": 100, "cd_in_lp": int(100 * per_lp), "knn": 0,
                          "ap": 0}
                time_s = {"nn": 0.1, "knn": 0.0, "rnn": 0.0, "ap": 0.0, "cd": 1.0, "total": 1.2}
                records.append({"job": {"experiment": "rrt_star_cubicles_res", "point": {"res": res, "N": 100},
                                        "seed": seed},
                                "result": {"chi": 0.1 * res, "counts": counts, "time_s": time_s, "solved": True,
                                           "scenario": "cubicles:robots=1", "inflation": "motion", "margin": 0.0,
                                           "sweep_margin_max": 100 * res, "new_state_check": "in-motion"}})
        with tempfile.TemporaryDirectory() as tmp:
            text = section_res(Study({}, records), Figures(tmp))
        text = text.markdown()
        self.assertIn("per motion, up to 2", text)  # 100 x 0.02
        self.assertIn("Per LP call we check 20 at RES = 0.01 (the paper: 19.8)", text)


class LazySection(unittest.TestCase):
    """Fig. 9b is also judged where the paper judges it: at 1.28 x the optimum,
    taken as the best cost any run found."""

    def test_times_at_the_papers_level(self):
        sys.path.insert(0, os.path.join(ROOT, "tools"))
        from nncd_report.plots import Figures
        from nncd_report.runs import Study
        from nncd_report.sections.lazy import section_lazy
        # (connect, n) -> (seconds, cost): K-NN reaches 128 at 0.4 s, the heuristic at 0.1 s.
        curves = {"knn": [(1000, 0.2, 200.0), (2000, 0.4, 128.0), (4000, 0.8, 110.0)],
                  "rnn-heuristic": [(1000, 0.1, 128.0), (2000, 0.2, 115.0), (4000, 0.4, 100.0)],
                  "rnn": [(1000, 0.05, None), (2000, 0.1, None), (4000, 0.2, None)]}
        records = []
        for connect, points in curves.items():
            for n, seconds, c in points:
                for seed in (1, 2):
                    result = {"solved": c is not None, "cost": c, "time_s": {"total": seconds}, "vertices": n // 3,
                              "edges": n, "radius": 1.0 if connect == "rnn" else 2.0, "scenario": "cubicles"}
                    records.append({"job": {"experiment": "lazy_sprm_star_cost", "seed": seed,
                                            "point": {"scenario": "cubicles", "connect": connect, "n": n}},
                                    "result": result})
        with tempfile.TemporaryDirectory() as tmp:
            text = section_lazy(Study({}, records), Figures(tmp)).markdown()
        self.assertIn("| cubicles | 128 (1.28 x 100) | 100 ms | not reached | 400 ms | 4 |", text)
        self.assertIn("at 1.28 x the best cost 4", text)
        self.assertIn("**Agrees.**", text)
        # A larger eta (lazy_sprm_star_cost_eta) reaches the same level sooner: the table and the why.
        def eta_runs(eta, points, radius):
            """lazy_sprm_star_cost_eta runs at one eta: (n, seconds, cost) per point, eta x n edges."""
            for n, seconds, c in points:
                for seed in (1, 2):
                    records.append({"job": {"experiment": "lazy_sprm_star_cost_eta", "seed": seed,
                                            "point": {"scenario": "cubicles", "connect": "rnn-heuristic", "eta": eta,
                                                      "n": n}},
                                    "result": {"solved": True, "cost": c, "time_s": {"total": seconds},
                                               "vertices": n // 3, "edges": int(n * eta), "radius": radius,
                                               "scenario": "cubicles"}})

        eta_runs(2.0, ((1000, 0.05, 126.0), (2000, 0.1, 100.0)), 3.0)
        with tempfile.TemporaryDirectory() as tmp:
            text = section_lazy(Study({}, records), Figures(tmp)).markdown()
        # K-NN's best mean cost is 110 (0.8 s); eta = 2 reaches it at 0.081 s, eta = 1 at 0.267 s.
        self.assertIn("| cubicles | 2 | 2000 | 6.01 | 100 | 50 ms | 8 | 80.8 ms (110) | 9.9 |", text)
        self.assertIn("K-NN / heuristic is 3 at eta = 1, 9.9 at eta = 2", text)
        self.assertIn("grows with the neighbours a larger eta buys it", text)
        # eta = 3 slower than eta = 2 (K-NN / eta 3 below 9.9): not "grows", the best eta is named.
        eta_runs(3.0, ((1000, 0.07, 126.0), (2000, 0.14, 100.0)), 4.0)
        with tempfile.TemporaryDirectory() as tmp:
            text = section_lazy(Study({}, records), Figures(tmp)).markdown()
        self.assertNotIn("grows with the neighbours a larger eta buys it", text)
        self.assertIn("so a larger eta than 1 raises it, most at eta = 2, not at the largest", text)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--nncd", default=NNCD, help="the nncd binary (asked for each scene's m)")
    args, rest = ap.parse_known_args()
    NNCD = args.nncd
    unittest.main(argv=[sys.argv[0]] + rest)
