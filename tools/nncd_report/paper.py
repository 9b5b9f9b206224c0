"""The paper's numbers and claims, read once from paper.json beside this file.

The sections compare against these instead of literals of their own, so every
value taken from the paper is in one file that can be checked against the
paper line by line; the "_about" key there says where each entry comes from.
"""

import json
import os

PATH = os.path.join(os.path.dirname(os.path.abspath(__file__)), "paper.json")

with open(PATH) as f:
    PAPER = json.load(f)


def cite():
    """The paper as the report names it: authors, venue and year."""
    p = PAPER["paper"]
    return f"{p['authors']}, {p['venue']} {p['year']}"
