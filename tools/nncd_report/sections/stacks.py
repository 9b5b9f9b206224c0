"""Both software stacks: the experiments whose planner OMPL 1.5 has also run
on the paper's stack (`nncd plan --stack ompl`: OMPL's planner of the same
algorithm, its GNAT and motion validator, the checker each part names
underneath: FCL as OMPL.app calls it, or nncd's where it inflates), beside
nncd's own planners. Per figure: chi on both stacks, the paper's claim
decided on each (a trend of chi; Fig. 6a's rise to a peak inside the range;
Fig. 9b's time to a cost, K-NN's over the heuristic's), and whether a
difference in chi between them comes from the algorithm (the two planners
do different amounts of work: their counts differ) or from the primitives'
constants (the same work at another cost per call)."""

import math

import numpy as np

from ..formatting import DASH, fmt, fmt_seconds, fmt_stat, table
from ..paper import PAPER
from ..plots import chi_plot
from ..runs import chi, count, nn_share_of_total, per_call, str_sort, t_cd, t_nn
from ..stats import by_point, peak, trend, trend_word, verdict
from .common import Section, scenario_note
from .hypercube import peak_words
from .lazy import AGREES_AT, SCHEMES, decisive_ratio, scene_summary

def trend_judge(sign):
    """The paper states a trend of chi (+1 rises, -1 falls): a group agrees when its chi has it."""
    def judge(pts, x):
        tr = trend(pts, by_point(x), chi)
        return tr.sign == sign, f"chi {tr}"
    judge.claim = lambda x: f"chi {trend_word(sign)} with {x}"
    return judge


def peak_judge(pts, x):
    """Fig. 6a: chi rises, peaks and converges, so a group agrees when its peak is inside the range."""
    pk = peak([(p.point[x], p.mean(chi)) for p in pts])
    if pk is None:
        return False, "too few points for a peak"
    return pk.inside, peak_words(pk, x)


peak_judge.claim = lambda x: f"chi first rises with {x}, then converges (its peak inside the range of {x})"

def share_judge(sign):
    """Fig. 5: NN's share of the run has the paper's trend and, read literally ("most of the time"), is
    above a half at the largest x. The paper's figure is one N (its Table 3's 80K): only the largest group
    decides, the smaller ones are reported."""
    def judge(pts, x):
        tr = trend(pts, by_point(x), nn_share_of_total)
        last = pts[-1].mean(nn_share_of_total) if pts else None
        agrees = tr.sign == sign and last is not None and last > 0.5
        return agrees, (f"NN's share of the total {tr}, {fmt(100 * last, 2)}% at {x} = {pts[-1].point[x]}"
                        if last is not None else f"NN's share of the total {tr}")
    judge.claim = lambda x: f"NN's share of the run {trend_word(sign)} with {x} to most of the time"
    judge.y, judge.ylabel, judge.slug = nn_share_of_total, "T_NN / total", "nn_share"
    judge.largest_group_only = True
    return judge


# (OMPL's experiment, nncd's, figure, x key, x label, group key or None, filter on both, OMPL planner, judge)
PAIRS = [
    ("rrt_star_cubicles_d_ompl", "rrt_star_cubicles_d", "Fig. 4", "d", "d (C-space dimension)", "N", {},
     "RRTstar", trend_judge(PAPER["fig4"]["chi_trend"])),
    ("rrt_star_cubicles_d_ompl", "rrt_star_cubicles_d", "Fig. 5", "d", "d (C-space dimension)", "N", {},
     "RRTstar", share_judge(PAPER["fig5"]["nn_share_trend"])),
    ("rrt_star_cubicles_open_d_ompl", "rrt_star_cubicles_open_d", "Fig. 4 (open rooms)", "d",
     "d (C-space dimension)", "N", {}, "RRTstar", trend_judge(PAPER["fig4"]["chi_trend"])),
    ("rrt_star_cubicles_open_d_ompl", "rrt_star_cubicles_open_d", "Fig. 5 (open rooms)", "d",
     "d (C-space dimension)", "N", {}, "RRTstar", share_judge(PAPER["fig5"]["nn_share_trend"])),
    ("sprm_star_hypercube_ompl", "sprm_star_hypercube", "Fig. 6a", "d", "d", "mu", {"connect": "rnn"},
     "PRMstar (R-NN: nncd's rule at Eq. 1's radius)", peak_judge),
    ("sprm_star_hypercube_ompl", "sprm_star_hypercube", "Fig. 6b", "d", "d", "mu", {"connect": "knn"}, "PRMstar",
     trend_judge(PAPER["fig6b"]["chi_trend"])),
    ("lbt_rrt_polygons_ompl", "lbt_rrt_polygons", "Fig. 7", "polygons", "polygons (m grows with them)", "sequence",
     {}, "LBTRRT", trend_judge(PAPER["fig7"]["chi_trend"])),
    ("rrt_star_cubicles_res_ompl", "rrt_star_cubicles_res", "Fig. 8", "res", "RES", None, {}, "RRTstar",
     trend_judge(PAPER["fig8"]["chi_trend"])),
]

# Counts within this factor of each other: the two planners do the same work.
SAME_WORK = 1.5


def within(v):
    """Two stacks' ratio small enough to call the same."""
    return v is not None and 1 / SAME_WORK <= v <= SAME_WORK


def nn_calls(r):
    c = r["counts"]
    return c["nn"] + c["knn"] + c["rnn"] + c.get("ap", 0)


def geo_median(ratios):
    v = [x for x in ratios if x is not None and x > 0 and math.isfinite(x)]
    return float(np.exp(np.median(np.log(v)))) if v else None


def ratio(a, b):
    return a / b if a is not None and b not in (None, 0) else None


def checker_note(study, ompl_exp, nncd_exp):
    """Which checker each stack's runs had underneath (the run record's `checker`)."""
    def names(exp):
        return ", ".join(f"`{c}`" for c in sorted({r.get("checker", "?") for p in study.of(exp) for r in p.runs})) \
            or "none (no run)"
    return f"Checker underneath: {names(ompl_exp)} on OMPL's stack, {names(nncd_exp)} on nncd's."


def both_differ(differs_on):
    """Where the claim fails on both stacks, it fails on OMPL's planner and structures too: the paper's own
    set-up, so not an artefact of nncd's primitives."""
    both = [g for g in differs_on["nncd"] if g in differs_on["OMPL"]]
    if not both:
        return ""
    at = "" if both == ["every point"] else f" at {', '.join(both)}"
    return (f"It fails on both stacks{at}: on OMPL's planner, OMPL's GNAT and motion validator too, the paper's "
            "own set-up, so there the data do not support the claim, whatever nncd's primitives cost. ")


def pair_section(study, figures, ompl_exp, nncd_exp, figure, x, xlabel, group, where, planner, judge):
    groups = study.values(ompl_exp, group) if group else [None]
    series, verdicts, words, differs_on = [], {}, [], {}
    for stack, exp in (("nncd", nncd_exp), ("OMPL", ompl_exp)):
        flags, any_runs, judged_runs = [], False, False
        agreeing, differing = [], []
        differs_on[stack] = differing
        judged = groups[-1:] if group and getattr(judge, "largest_group_only", False) else groups
        for g in groups:
            sel = dict(where, **({group: g} if group else {}))
            pts = sorted((p for p in study.of(exp, **sel) if p.runs), key=lambda p: p.point[x])
            label = f"{stack}" + (f", {group} = {g:g}" if group and isinstance(g, (int, float)) else
                                  f", {group} = {g}" if group else "")
            series.append((label, [(p.point[x], p) for p in pts]))
            any_runs = any_runs or bool(pts)
            agrees, said = judge(pts, x)
            if g not in judged:
                words.append(f"{label}: {said} (not judged: the paper's figure is one {group}, judged at the largest)")
                continue
            judged_runs = judged_runs or bool(pts)
            flags.append(agrees)
            words.append(f"{label}: {said}")
            if pts:
                where_g = (f"{group} = {g:g}" if isinstance(g, (int, float)) else f"{group} = {g}") if group \
                    else "every point"
                (agreeing if agrees else differing).append(where_g)
        # The paper's claim, at every group (every N, mu, sequence); where it
        # holds at some groups only, the verdict names them.
        verdicts[stack] = verdict(all(flags) if any_runs and judged_runs else None)
        if agreeing and differing and group:
            verdicts[stack] = f"**Agrees at {', '.join(agreeing)}; differs at {', '.join(differing)}.**"
    slug = ompl_exp + ("_" + "_".join(str(v) for v in where.values()) if where else "")
    if hasattr(judge, "y"):  # a claim about another quantity than chi: plot that one
        plot = chi_plot(figures, f"stacks_{slug}_{judge.slug}",
                        f"{figure}: {judge.ylabel} on both stacks ({planner} vs nncd)", xlabel, series, y=judge.y,
                        ylabel=judge.ylabel)
    else:
        plot = chi_plot(figures, f"stacks_{slug}", f"{figure}: chi on both stacks ({planner} vs nncd)", xlabel,
                        series)
    # Matched points: the same point key on both stacks.
    rows, work, cd_cost, nn_cost, chis = [], [], [], [], []
    order = (lambda p: (str_sort(p.point.get(group)), str_sort(p.point[x]))) if group else \
        (lambda p: str_sort(p.point[x]))
    for p in sorted((p for p in study.of(ompl_exp, **where) if p.runs), key=order):
        sel = dict(where, **{k: v for k, v in p.point.items()})
        q = next((q for q in study.of(nncd_exp, **sel) if q.runs), None)
        if q is None:
            continue
        r_cd = ratio(p.mean(count("cd")), q.mean(count("cd")))
        r_nn = ratio(p.mean(nn_calls), q.mean(nn_calls))
        c_cd = ratio(p.mean(per_call(t_cd, count("cd"))), q.mean(per_call(t_cd, count("cd"))))
        c_nn = ratio(p.mean(per_call(t_nn, nn_calls)), q.mean(per_call(t_nn, nn_calls)))
        r_chi = ratio(p.mean(chi), q.mean(chi))
        work += [r_cd, r_nn]
        cd_cost.append(c_cd)
        nn_cost.append(c_nn)
        chis.append(r_chi)
        rows.append([", ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in p.point.items()
                               if k not in where), fmt_stat(q.stat(chi)), fmt_stat(p.stat(chi)), fmt(r_cd, 2),
                     fmt(r_nn, 2), fmt(c_cd, 2), fmt(c_nn, 2)])
    body = [f"### {figure} on both stacks: OMPL's {planner} beside nncd's planner\n\n"
            f"Claim checked here: {judge.claim(x)} (the figure's own section adds its other criteria).",
            scenario_note(study, ompl_exp),
            checker_note(study, ompl_exp, nncd_exp),
            plot,
            table(["point", "chi nncd [p20, p80]", "chi OMPL [p20, p80]", "#CD OMPL / nncd", "#NN calls OMPL / nncd",
                   "s per CD call OMPL / nncd", "s per NN call OMPL / nncd"], rows)]
    if rows:
        cd_w, nn_w = geo_median(work[0::2]), geo_median(work[1::2])
        chi_r, cd_r, nn_r = geo_median(chis), geo_median(cd_cost), geo_median(nn_cost)
        same_work = within(cd_w) and within(nn_w)
        same_cost = within(cd_r) and within(nn_r)
        counts = f"OMPL's planner makes {fmt(cd_w, 2)} times nncd's CD calls and {fmt(nn_w, 2)} times its NN calls"
        source = ("neither: the two stacks do the same work at the same cost per call" if same_work and same_cost
                  else f"the primitives' constants: the same work ({counts}) at another cost per call" if same_work
                  else f"the algorithm: different work ({counts}) at about the same cost per call" if same_cost
                  else f"both the algorithm ({counts}) and the primitives' constants")
        body.append(
            f"**Paper vs both stacks ({figure}).** The paper: {judge.claim(x)}. "
            f"Ours: {'; '.join(words)}. nncd's stack: {verdicts['nncd']} OMPL's stack: "
            f"{verdicts['OMPL']} " + both_differ(differs_on) + f"OMPL's chi is {fmt(chi_r, 2)} times nncd's "
            f"(median over the points); a CD "
            f"call costs {fmt(cd_r, 2)} times and an NN call {fmt(nn_r, 2)} times nncd's there. The difference "
            f"comes from {source}.")
    return body, verdicts


# Fig. 9b on both stacks: (OMPL's experiment, nncd's, figure, OMPL planner).
LAZY_PAIR = ("lazy_sprm_star_cost_ompl", "lazy_sprm_star_cost", "Fig. 9b",
             "LazyPRMstar (R-NN: nncd's rule at Eq. 1's radius)")


def best_cost(study, exps, scenario):
    """The best cost any solved run of these experiments found on the scene: the optimum both stacks'
    levels are taken from."""
    return min((r["cost"] for exp in exps for p in study.of(exp, scenario=scenario) for r in p.runs
                if r.get("solved")), default=None)


def lazy_pair_section(study, ompl_exp, nncd_exp, figure, planner):
    """Fig. 9b's claim on both stacks: K-NN's time over the heuristic's to the paper's level (1.28 x the best
    cost either stack found on the scene; at the common level where a scheme does not reach it), per scene."""
    scenarios = study.values(ompl_exp, "scenario")
    flags, words, rows, differs_on = {"nncd": [], "OMPL": []}, [], [], {"nncd": [], "OMPL": []}
    for scenario in scenarios:
        optimum = best_cost(study, [ompl_exp, nncd_exp, "lazy_sprm_star_cost_eta"], scenario)
        for stack, exp in (("nncd", nncd_exp), ("OMPL", ompl_exp)):
            sm = scene_summary(study, exp, scenario, optimum=optimum)
            decisive = decisive_ratio(sm)
            if decisive is not None:
                flags[stack].append(decisive >= AGREES_AT)
                if decisive < AGREES_AT:
                    differs_on[stack].append(f"`{scenario}`")
            rows.append([f"`{scenario}`", stack, fmt(sm["paper_level"], 4),
                         *[fmt_seconds(sm["paper_times"][c]) if sm["paper_times"][c] is not None else "not reached"
                           for c, *_ in SCHEMES], fmt(sm["paper_ratio"], 3), fmt(sm["ratio"], 3),
                         *[fmt(sm["epv"][c], 3) for c, *_ in SCHEMES]])
            at = "at the paper's level" if sm["paper_ratio"] is not None else "at the common level"
            words.append(f"{stack} on `{scenario}`: K-NN / heuristic {fmt(decisive, 3)} {at}"
                         if decisive is not None else f"{stack} on `{scenario}`: not measurable (a scheme did "
                                                      "not reach either level)")
    mixed = "**Agrees on some scenes, differs on others.**"
    verdicts = {stack: (verdict(all(f)) if f else verdict(None)) if len(set(f)) <= 1 else mixed
                for stack, f in flags.items()}
    body = [f"### {figure} on both stacks: OMPL's {planner} beside nncd's planner\n\n"
            f"Claim checked here: the heuristic reaches a given cost faster than K-NN (at least {AGREES_AT}x, "
            "the paper's tenfold being the target), timed to 1.28 x the best cost either stack found on the "
            "scene. OMPL's LazyPRMstar adds milestones without checking them, so its n counts samples as "
            "nncd's does.",
            scenario_note(study, ompl_exp), checker_note(study, ompl_exp, nncd_exp),
            table(["scene", "stack", "paper's level", *[f"time: {label}" for _, label, *_ in SCHEMES],
                   "K-NN / heuristic there", "at the common level",
                   *[f"edges per vertex: {label}" for _, label, *_ in SCHEMES]], rows)]
    if rows:
        body.append(f"**Paper vs both stacks ({figure}).** The paper: {PAPER['fig9b']['claim']} Ours: "
                    f"{'; '.join(words)}. nncd's stack: {verdicts['nncd']} OMPL's stack: {verdicts['OMPL']} "
                    + both_differ(differs_on))
    return body, verdicts


def section_stacks(study, figures):
    body = ["Every experiment whose planner OMPL 1.5 has runs again on the paper's software stack "
            "(`nncd plan --stack ompl`: OMPL's planner of the same algorithm, OMPL's GNAT and motion validator, "
            "and FCL as OMPL.app calls it underneath, or nncd's checker where the robot is inflated), with the "
            "same points. A figure whose claim holds on one stack and not the "
            "other is explained by the counts and the cost per call below."]
    summary = []
    for pair in PAIRS:
        ompl_exp, figure = pair[0], pair[2]
        if not study.of(ompl_exp):
            body.append(f"### {figure} on both stacks\n\nThis runs file has no job of experiment `{ompl_exp}`.")
            continue
        part, verdicts = pair_section(study, figures, *pair)
        body += [b for b in part if b]
        summary.append([figure, pair[7], verdicts["nncd"], verdicts["OMPL"]])
    ompl_exp, nncd_exp, figure, planner = LAZY_PAIR
    if study.of(ompl_exp):
        part, verdicts = lazy_pair_section(study, *LAZY_PAIR)
        body += [b for b in part if b]
        summary.append([figure, planner, verdicts["nncd"], verdicts["OMPL"]])
    else:
        body.append(f"### {figure} on both stacks\n\nThis runs file has no job of experiment `{ompl_exp}`.")
    if summary:
        body.insert(1, table(["figure", "OMPL planner", "nncd's stack", "OMPL's stack"], summary) or DASH)
    return Section("stacks", "Both stacks: the paper's figures on OMPL's planners and on nncd's", body)
