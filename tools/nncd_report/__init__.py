"""The study's report, split by concern; tools/report.py is its command line.

  inputs.py      reading the runs, radii and benchmark files (ReportError)
  formatting.py  numbers and Markdown tables as the report prints them
  stats.py       point summaries, trends, verdicts: the decisions taken from the data
  runs.py        the runs grouped by experiment and point; the quantities of one run
  plots.py       matplotlib set up for reproducible output; the shared plots
  paper.py       the paper's numbers and claims, read once from paper.json
  sections/      one module per section of report.md
  build.py       build_report(): every section in order, written as report.md

Each layer imports only those above it, so a section can be read with its
helpers and the paper's numbers it compares with, and nothing else.
"""
