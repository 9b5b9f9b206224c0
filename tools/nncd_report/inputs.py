"""Reading the report's input files: the study's runs file (JSON Lines), the
radii and Google Benchmark JSON files.

Kept apart from everything that interprets the data so that every malformed
input fails here, as a ReportError naming the file and, where it applies, the
line, before any figure is drawn.
"""

import json


class ReportError(Exception):
    """Bad input: the message names the file and, where it applies, the line."""


def read_json_lines(path):
    try:
        with open(path) as f:
            lines = f.readlines()
    except OSError as e:
        raise ReportError(f"{path}: cannot read: {e.strerror}")
    out = []
    for number, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            out.append((number, json.loads(line)))
        except json.JSONDecodeError as e:
            raise ReportError(f"{path}:{number}: not a JSON object: {e.msg} (column {e.colno})")
    if not out:
        raise ReportError(f"{path}: empty file (expected a study header and job lines)")
    return out


def load_runs(path):
    """(header, [record]) from a study runs file; records sorted by job index."""
    lines = read_json_lines(path)
    number, header = lines[0]
    if not isinstance(header, dict) or header.get("nncd_study") != 1:
        raise ReportError(f"{path}:{number}: expected the study header {{\"nncd_study\": 1, ...}} on the first line")
    records = []
    for number, rec in lines[1:]:
        job = rec.get("job") if isinstance(rec, dict) else None
        if not isinstance(job, dict) or not {"index", "experiment", "point", "seed"} <= job.keys():
            raise ReportError(f"{path}:{number}: expected a job record {{\"job\": {{index, experiment, point, "
                              f"seed, ...}}, \"result\" | \"error\"}}")
        if ("result" in rec) == ("error" in rec):
            raise ReportError(f"{path}:{number}: a job record has exactly one of \"result\" and \"error\"")
        if "result" in rec:
            for key in ("time_s", "counts", "chi"):
                if key not in rec["result"]:
                    raise ReportError(f"{path}:{number}: the result lacks \"{key}\"")
        records.append(rec)
    records.sort(key=lambda r: r["job"]["index"])
    return header, records


def load_json(path, kind):
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        raise ReportError(f"{path}: cannot read: {e.strerror}")
    except json.JSONDecodeError as e:
        raise ReportError(f"{path}:{e.lineno}: not valid JSON ({kind}): {e.msg}")
