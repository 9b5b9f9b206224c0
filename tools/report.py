#!/usr/bin/python3
"""The study's report: results/runs.jsonl -> report.md + figures (PNG, SVG).

  tools/report.py --runs FILE [--radii FILE] [--bench FILE] [--nncd PATH] --out DIR

Every figure and table of the paper that tools/study.py reproduces, each point
the mean over seeds with the 20th and 80th percentiles as error bars (as the
paper's Sec. 4.1), and beside each one the paper's result and ours. The
agreement is decided by code from the data (rank correlations, ratios), so the
words stay true when the data change. Output is a pure function of the inputs:
no clock, SVGs with a fixed hash salt and no date.

This file is the command line; the report itself is the package nncd_report/
beside it (one module per concern, one per section, the paper's numbers in
nncd_report/paper.json). The names below stay importable from `report` for
scripts and tests that import this file.
"""

import argparse
import os
import sys

from nncd_report.build import build_report
from nncd_report.formatting import DASH, fmt, fmt_count, fmt_int, fmt_seconds, fmt_stat, paper_table, table
from nncd_report.inputs import ReportError, load_json, load_runs, read_json_lines
from nncd_report.paper import PAPER
from nncd_report.plots import Figures
from nncd_report.runs import BREAKDOWN, Point, Study, chi, cost, count, t_nn, total
from nncd_report.sections.backends import section_backends
from nncd_report.sections.bench import section_bench
from nncd_report.sections.common import Section
from nncd_report.sections.header import machine_lines, run_sources, section_header
from nncd_report.sections.hypercube import section_hypercube
from nncd_report.sections.lazy import section_lazy
from nncd_report.sections.lbt import scene_m, section_lbt
from nncd_report.sections.mplb import section_mplb
from nncd_report.sections.radii import section_radii
from nncd_report.sections.res import section_res
from nncd_report.sections.rrt_d import RRT_D_SCENES, section_rrt_d
from nncd_report.stats import Stat, Trend, agree_sign, reach_time, stat, trend, verdict

__all__ = ["BREAKDOWN", "DASH", "Figures", "PAPER", "Point", "ROOT", "RRT_D_SCENES", "ReportError", "Section", "Stat",
           "Study", "Trend", "agree_sign", "build_report", "chi", "cost", "count", "fmt", "fmt_count", "fmt_int",
           "fmt_seconds", "fmt_stat", "load_json", "load_runs", "machine_lines", "main", "paper_table",
           "reach_time", "read_json_lines", "run_sources", "scene_m", "section_backends", "section_bench",
           "section_header", "section_hypercube", "section_lazy", "section_lbt", "section_mplb", "section_radii",
           "section_res", "section_rrt_d", "stat", "t_nn", "table", "total", "trend", "verdict"]

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", required=True, help="the study's runs file (JSON Lines, merged)")
    ap.add_argument("--radii", help="results/radii.json")
    ap.add_argument("--bench", help="Google Benchmark JSON from build/bin/bench (optional)")
    ap.add_argument("--nncd", default=os.path.join(ROOT, "build", "bin", "nncd"),
                    help="the nncd binary, asked for each scene's obstacle complexity m")
    ap.add_argument("--out", required=True, help="output directory: report.md and figures/")
    args = ap.parse_args(argv)
    try:
        os.makedirs(args.out, exist_ok=True)
        path, written = build_report(args.runs, args.radii, args.bench, args.out, args.nncd)
    except ReportError as e:
        print(f"report: error: {e}", file=sys.stderr)
        return 2
    print(f"report: wrote {path} and {len(written)} figures (PNG + SVG) under {os.path.join(args.out, 'figures')}",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
