"""The unit-ball volumes and connection radii from results/radii.json (Eq. 1,
k_n, the Sec. 5.3 heuristic's radius), beside the paper's Table 6."""

from ..formatting import DASH, fmt, table
from ..inputs import ReportError
from ..paper import PAPER
from .common import Section

TABLE6 = PAPER["table6"]


def section_radii(radii, path):
    if radii is None:
        return Section("radii", "Unit-ball volumes and connection radii", ["No radii file was given (--radii)."])
    if not isinstance(radii, list):
        raise ReportError(f"{path}: expected a JSON array of {{spec, n, space, dimension, ...}}")
    specs, ns = {}, sorted({r.get("n") for r in radii if isinstance(r, dict) and "n" in r})
    for i, r in enumerate(radii):
        if not isinstance(r, dict) or not {"spec", "n", "dimension", "unit_ball_volume", "r_n"} <= r.keys():
            raise ReportError(f"{path}: entry {i}: expected {{spec, n, space, dimension, unit_ball_volume, measure, "
                              f"r_n, k_n}}")
        specs.setdefault(r["spec"], {})[r["n"]] = r
    rows = []
    for spec, by_n in specs.items():
        first = next(iter(by_n.values()))
        heur = [by_n[n].get("heuristic_r_n") if n in by_n else None for n in ns]
        rows.append([f"`{spec}`", f"`{first.get('space', spec)}`", first["dimension"], fmt(first.get("measure"), 4),
                     fmt(first["unit_ball_volume"], 5), *[fmt(by_n[n]["r_n"] if n in by_n else None, 4) for n in ns],
                     *[fmt(by_n[n].get("k_n") if n in by_n else None) for n in ns],
                     *[fmt(h, 4) for h in heur],
                     f"`{first['effective_space']}`" if first.get("effective_space") else DASH])
    heads = (["spec", "space (weights)", "d", "measure", "unit-ball volume"] + [f"r_n, n={n:,}" for n in ns] +
             [f"k_n, n={n:,}" for n in ns] + [f"heuristic r_n, n={n:,}" for n in ns] + ["heuristic's space"])
    text = ("Eq. 1 with eta = 1 over the whole space (mu(X_free) = mu(X)); k_n = e (1 + 1/d) log n; the "
            "Sec. 5.3 heuristic's radius where it applies (a dash: the space is not a product the heuristic "
            "projects). The paper's Table 6 gives B(1): "
            + ", ".join(f"{volume} ({space})" for space, volume in TABLE6["unit_ball_volumes"]) + ".")
    return Section("radii", "Unit-ball volumes and connection radii", [text, table(heads, rows)])
