"""What the report's sections share: the Section and how one is finished
(figures kept, the comparison with the paper dropped when the runs file has
no job of the experiment), the note on failed jobs, and the counts and
new-state-check wording several sections print.
"""

from dataclasses import dataclass

from ..formatting import fmt_count
from ..runs import count


@dataclass
class Section:
    anchor: str
    title: str
    body: list

    def markdown(self):
        return f'<a id="{self.anchor}"></a>\n## {self.title}\n\n' + "\n\n".join(self.body)


def finish(study, experiment, anchor, title, body):
    """The section; when the runs file has no job of the experiment, its figures stay (empty) and the
    comparison with the paper says so instead of judging nothing."""
    body = [b for b in body if b]
    if not study.of(experiment):
        body = [b for b in body if not b.startswith("**Paper vs nncd")]
        body.insert(0, f"This runs file has no job of experiment `{experiment}` (the study ran without it), so "
                       "there is nothing to compare with the paper here.")
    return Section(anchor, title, body)


def failure_note(study, experiment):
    fails = study.failures(experiment)
    if not fails:
        return None
    common = max(set(fails), key=lambda m: (fails.count(m), m))
    return (f"**{len(fails)} failed job(s)** in this experiment (not in the means); "
            f"the most common error: `{common}`.")


def scenario_note(study, experiment):
    """Which scene(s) the experiment's runs used, as `nncd plan` recorded them (job order)."""
    seen = []
    for p in study.of(experiment):
        for r in p.runs:
            if r.get("scenario") and r["scenario"] not in seen:
                seen.append(r["scenario"])
    if not seen:
        return None
    if len(seen) == 1:
        return f"Scene: `{seen[0]}`."
    return f"Scenes ({len(seen)}): `{seen[0]}` to `{seen[-1]}`."


def counts_row(p, names):
    return [fmt_count(p.mean(count(c))) for c in names]


def new_state_check(points):
    """How the runs' rrt_star checked the state it steered to ("in-motion",
    OMPL's order, or "separate"); runs from before the option were separate."""
    orders = {r.get("new_state_check", "separate") for p in points for r in p.runs}
    return orders.pop() if len(orders) == 1 else "mixed"


def lpa_order_note(points):
    """Why #LP-A is or is not N, from the runs' own order."""
    order = new_state_check(points)
    if order == "in-motion":
        return ("our rrt_star checks the new state inside LP-A, as OMPL's DiscreteMotionValidator does inside "
                "checkMotion, so every iteration that steered is an LP-A call")
    return ("these runs checked the new state by CD outside LP (`--new-state-check separate`) and called LP-A "
            "only when it was valid, whereas OMPL's DiscreteMotionValidator checks it inside checkMotion")
