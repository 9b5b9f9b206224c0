"""The report's first section: the runs file, the machines and builds of its
shards, the parallelism, the runs per point, and how the time is split into
T_NN, T_CD and the rest."""

import os

from ..formatting import DASH, fmt
from .common import Section


def run_sources(header):
    """The headers a runs file came from: its merged shards, or itself."""
    shards = header.get("merged_from") or []
    return shards if shards else [header]


def machine_lines(header):
    """One line per distinct machine and build of the shards (a merged file
    keeps every shard's header in merged_from; load is per shard)."""
    sources = run_sources(header)
    machines, builds = {}, {}
    for h in sources:
        m, b = h.get("machine", {}) or {}, h.get("build", {}) or {}
        key = (m.get("host", "?"), m.get("cpu", "?"), m.get("cores", "?"), m.get("kernel", "?"))
        machines.setdefault(key, []).append(m.get("load_at_start"))
        bkey = (b.get("commit", "?"), b.get("CMAKE_BUILD_TYPE", "?"), b.get("CMAKE_CXX_COMPILER", "?"),
                b.get("CMAKE_CXX_FLAGS_RELEASE", "?"))
        builds.setdefault(bkey, 0)
        builds[bkey] += 1
    lines = []
    label = "Machine" if len(machines) == 1 else f"Machines ({len(machines)})"
    for (host, cpu, cores, kernel), loads in machines.items():
        known = [x for x in loads if x is not None]
        load = (fmt(known[0], 3) if len(known) == 1 else
                f"{fmt(min(known), 3)} to {fmt(max(known), 3)} over {len(known)} shards" if known else DASH)
        lines.append(f"- {label}: {host}, {cpu}, {cores} cores, kernel {kernel}, load average at start {load}.")
    label = "Build" if len(builds) == 1 else f"Builds ({len(builds)}: the shards differ)"
    for (commit, build_type, compiler, flags), n in builds.items():
        lines.append(f"- {label}: commit `{commit}`, {build_type}, {compiler} `{flags}`"
                     + (f" ({n} shards)" if len(builds) > 1 else "") + ".")
    return lines


def section_header(header, study, runs_path):
    recs = study.records
    failed = sum(1 for r in recs if "error" in r)
    seeds = {}
    for r in recs:
        job = r["job"]
        seeds.setdefault((job["experiment"], tuple(sorted(job["point"].items()))), set()).add(job["seed"])
    per_point = sorted({len(s) for s in seeds.values()})
    sources = run_sources(header)
    parallel = sorted({h.get("jobs_parallel") for h in sources if h.get("jobs_parallel") is not None})
    started = sorted(str(h["started"]) for h in sources if h.get("started"))
    lines = [
        f"- Runs file: `{os.path.basename(runs_path)}`, mode `{header.get('mode', '?')}`, manifest "
        f"`{str(header.get('manifest', '?'))[:12]}`, started {started[0] if started else '?'}"
        + (f" (first of {len(sources)} shards)" if len(sources) > 1 else "") + ".",
        *machine_lines(header),
        f"- Jobs run at once: {', '.join(map(str, parallel)) or '?'}"
        + (" (parallel jobs share the cores, caches and memory bandwidth: times are comparable within this run, "
           "not with a run at another parallelism)" if (max(parallel) if parallel else 1) > 1 else "")
        + (" (the shards differ)" if len(parallel) > 1 else "") + ".",
        f"- Runs per point: {', '.join(map(str, per_point)) or DASH}; jobs in this file: {len(recs)} of "
        f"{header.get('jobs_total', '?')} in the study; failed: {failed}.",
    ]
    for shard in header.get("merged_from", []) or []:
        sm = shard.get("machine", {})
        where = shard.get("shard", {})
        lines.append(f"- Merged shard {where.get('index', '?')}/{where.get('count', '?')}:"
                     f" {sm.get('host', '?')} ({sm.get('cpu', '?')}), {shard.get('jobs_parallel', '?')} at once, "
                     f"load {fmt(sm.get('load_at_start'), 3)}.")
    timing = (
        "How time is split (apps/plan_command.cpp, lib/include/nncd/profile/profile.hpp): `total` is the planner's "
        "wall time; `nn`, `knn`, `rnn`, `ap` are nearest (with index build/insert), k-nearest, radius and "
        "all-pairs queries, and T_NN is their sum; the batch planners of the paper's experiments ask one radius "
        "query per vertex (`--neighborhoods per-vertex`, as the paper's Table 2 counts them), the NN-backend "
        "section's use nncd's default, one all-pairs call; `cd` is every CD call, those inside LP included, and is T_CD; `cd_in_lp` is the part "
        "of `cd` made inside LP; `lp` is every LP call including its CD calls, so `lp - cd_in_lp` is LP's own work "
        "(interpolation), outside T_CD; `graph` is graph search; `other` = total - T_NN - T_CD - graph - "
        "(lp - cd_in_lp). chi = T_NN / T_CD, as the paper (which counts CD inside LP as CD time). Times have the "
        "calibrated cost of reading the clock taken off. Each point is the mean over its runs; error bars and "
        "[p20, p80] are the 20th and 80th percentiles (linear interpolation).")
    return Section("setup", "Machine, build and method", ["\n".join(lines), timing])
