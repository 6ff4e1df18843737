"""P(goal | actions, the sentence's kind): the goals whose template the benchmark can never pose the heard kind on
have no mass.

The benchmark poses change_state only on templates with a state a robot verb sets on a movable object (spec
section 10: goals 1, 4, 5, 6, 11, 15, 16, 21, 22, 23, 29, 48, 50, 51, 67, 68; on the others its generator loops
for ever). A change_state sentence therefore rules out every other template, though plan recognition (which has
not heard the sentence) gives them mass, and a goal such as "clean the floor" still has useful change_state pairs
(soak the rag it needs). bring_me and move_to are posed on every template: their posterior is unchanged.
The rule is the generator's own (`generation.kinds.kind_possible`), read from the domain's data.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np


@lru_cache(maxsize=16)
def posable_templates(domain_path: str | None, kind_name: str) -> frozenset[int] | None:
    """The ids of the templates the benchmark can pose `kind_name` on (None: every template)."""
    from ..generation.kinds import kind_possible, load_tasks
    from ..generation.placement import load_placement
    from ..kinds import kind_of
    from ..logic import load_domain

    kind = kind_of(kind_name)
    domain = load_domain(domain_path) if domain_path is not None else load_domain()
    full = domain.goal_space("full")
    placement, tasks = load_placement(domain_path), load_tasks(domain_path)
    ids = frozenset(t.id for t in full.all_templates if kind_possible(kind, full.patterns[t.id], placement, tasks))
    return None if len(ids) == len(full.all_templates) else ids


def kind_mask(goals, kind_name: str, domain_path: str | None = None) -> np.ndarray | None:
    """Per goal: can its template be posed as `kind_name` (None: every goal can). A goal without a template id
    counts as posable."""
    ids = posable_templates(domain_path, kind_name)
    if ids is None:
        return None
    tids = goals.template_ids() if hasattr(goals, "template_ids") else [getattr(g, "template_id", None)
                                                                         for g in goals]
    return np.array([t is None or t in ids for t in tids], dtype=bool)


def condition_on_kind(posterior, kind_name: str, domain_path: str | None = None):
    """The posterior given that the sentence poses `kind_name`: the goals the benchmark cannot pose it on get
    probability 0 and the rest are renormalised (`GoalPosterior.reweighted`). Unchanged when every goal is
    posable, or when no posable goal has mass (the words then decide, as with no goal)."""
    mask = kind_mask(posterior.goals, kind_name, domain_path)
    if mask is None or mask.all():
        return posterior
    probs = np.where(mask, np.asarray(posterior.probs, dtype=np.float64), 0.0)
    total = float(probs.sum())
    if not total > 0:
        return posterior
    return posterior.reweighted(probs / total)
