"""The benchmarks section from build/bin/bench's Google Benchmark JSON: the
machine, the families and their variants, and the whole-planner chi of the
Chi/ family. Absent when no --bench file is given."""

from ..formatting import fmt, table
from ..inputs import ReportError
from .common import Section


def section_bench(bench, path):
    if bench is None:
        return None
    if not isinstance(bench, dict) or not isinstance(bench.get("benchmarks"), list):
        raise ReportError(f"{path}: expected Google Benchmark JSON with a \"benchmarks\" array")
    families = {}  # area -> {variant: benchmarks}
    for b in bench["benchmarks"]:
        parts = str(b.get("name", "?")).split("/")
        variants = families.setdefault(parts[0], {})
        variants[parts[1] if len(parts) > 1 else ""] = variants.get(parts[1] if len(parts) > 1 else "", 0) + 1
    ctx = bench.get("context", {})
    chi_rows = [[f"`{b['name']}`", fmt(b.get("real_time")) + " " + b.get("time_unit", ""), fmt(b.get("chi")),
                 fmt(b.get("n_cd")), fmt(b.get("n_rnn")), fmt(b.get("n_ap"))] for b in bench["benchmarks"]
                if str(b.get("name", "")).startswith("Chi/") and "chi" in b][:12]
    text = [f"`build/bin/bench` on {ctx.get('host_name', '?')} ({ctx.get('num_cpus', '?')} CPUs, "
            f"{ctx.get('mhz_per_cpu', '?')} MHz), {ctx.get('date', '?')}; Google Benchmark library build: "
            f"{ctx.get('library_build_type', '?')}. {len(bench['benchmarks'])} benchmarks in {len(families)} areas:",
            table(["area", "benchmarks", "variants"],
                  [[f"`{k}`", sum(v.values()), ", ".join(sorted(v))] for k, v in sorted(families.items())])]
    if chi_rows:
        text += ["Whole-planner chi from the `Chi/` family (first 12):",
                 table(["benchmark", "time", "chi", "#CD", "#R-NN", "#AP"], chi_rows)]
    return Section("bench", "Benchmarks (results/bench.json)", text)
