"""How the report prints numbers and tables (Markdown).

One place for the number formats so that every table and sentence prints a
value the same way, and a missing value always as DASH, never as nan.
"""

import math

DASH = "–"  # what a table prints for a value that does not exist


def fmt(x, digits=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return DASH
    if isinstance(x, int) or (abs(x) >= 100 and float(x).is_integer()):
        return f"{int(x):,}"
    if abs(x) >= 10 ** digits:
        return f"{x:,.0f}"
    return f"{x:.{digits}g}"


def fmt_int(x):
    return DASH if x is None or not math.isfinite(x) else f"{x:,.0f}"


def fmt_count(x):
    """Counts as the paper prints them: 4.2K, 1,105K."""
    if x is None or not math.isfinite(x):
        return DASH
    if x < 1000:
        return f"{x:.0f}"
    return f"{x / 1000:.1f}K" if x < 1e5 else f"{x / 1000:,.0f}K"


def parse_count(text):
    """A count as the paper prints it, back to a number: "4.2K" -> 4200, "1,105K" -> 1105000, "12,800" -> 12800."""
    t = text.replace(",", "").strip()
    scale = 1000 if t.endswith("K") else 1
    return float(t.rstrip("K")) * scale


def fmt_stat(s, digits=3):
    return DASH if s is None else f"{fmt(s.mean, digits)} [{fmt(s.lo, digits)}, {fmt(s.hi, digits)}]"


def fmt_seconds(x):
    return DASH if x is None else (f"{x * 1e3:.3g} ms" if x < 1 else f"{x:.3g} s")


def table(headers, rows):
    out = ["| " + " | ".join(headers) + " |", "|" + "|".join("---" for _ in headers) + "|"]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out)


def paper_table(caption, headers, rows):
    return f"*{caption}*\n\n" + table(headers, rows)


def solved_cell(p):
    runs = len(p.runs) + len(p.failed)
    return f"{p.solved}/{runs}" + (f" ({len(p.failed)} failed)" if p.failed else "")
