"""The reranker's data seam: `Candidate`, `RerankExample`, the fixed feature order, object descriptions.

A candidate is one object the symbolic stages propose, with its own description tokens (what the object *is*:
class, subclass, type, state words, colour, size, where it is) and a vector of numeric features from those stages.
The features are always in the order of `FEATURE_NAMES`; a stage that cannot provide one writes its neutral value
(`FEATURE_NEUTRAL`). `candidate_from_object` builds a candidate from a world object plus whatever symbolic scores
the caller has; it computes the generic features (word overlap with the sentence, what the human touched) itself.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Mapping, Sequence

import numpy as np

from ...world import World
from ...ranking import order, snap

# -- the fixed feature order ---------------------------------------------------------------------------------------
#: Index constants (use these, not bare numbers).
F_LISTENER_PROB = 0  # P(object in A(m) | sentence, actions) from the pragmatic listener (L_depth)
F_LISTENER_LOGPROB = 1  # log max(P, 1e-6) of the same
F_LITERAL_PROB = 2  # the same under the literal listener L_0 (context prior x literal truth)
F_PRIOR_PROB = 3  # P(object in A(m) | actions) before the sentence (the listener's context prior)
F_P_USEFUL = 4  # plan recognition's P(useful) for the object
F_PLAN_LENGTH = 5  # robot's plan length (steps) to hand the object over
F_LITERAL = 6  # 1 if the sentence is literally true of the object (in A(u)), else 0
F_PARSE_FAILED = 7  # 1 if the symbolic parser could not read the sentence (listener fell back), same for all
F_WORD_OVERLAP = 8  # number of the sentence's content words found in the object's description
F_OVERLAP_FRAC = 9  # that number / number of content words of the sentence (0 when it has none)
F_TYPE_HANDLED = 10  # 1 if the human picked up an object of this type, else 0
F_TOUCHED = 11  # 1 if the human itself picked up or put this very object, else 0
F_LISTENER_TOP = 12  # 1 for the listener's own choice (its most probable object), else 0
F_LISTENER_RATIO = 13  # listener_prob / the largest listener_prob among the candidates (0 if that is 0)
# v5: how sure the symbolic side is (fiser's decision rule and plan recognition); episode-level values are the
# same for every candidate of an example (the model scores each candidate on its own, so it must see them there)
F_EXPECTED = 14  # fiser's expected success E(o) of this object (its decision rule; 0 when not among its top ones)
F_PICK_EXPECTED = 15  # E(fiser's own pick), episode-level (0 when fiser reported no values)
F_EXPECTED_GAP = 16  # E(pick) - E(best other object), episode-level (E(pick) when it is the only one)
F_EXPECTED_KNOWN = 17  # 1 if fiser's expected-success rule decided (it reported values), episode-level
F_GOAL_TOP = 18  # largest P(g | actions) of plan recognition, episode-level
F_GOAL_ENTROPY = 19  # entropy (nats) of plan recognition's top-5 goals + the rest as one outcome, episode-level
F_HEARD_GOAL_TOP = 20  # largest P(g | actions, sentence) (fiser's sentence-updated goals), episode-level

FEATURE_NAMES: tuple[str, ...] = (
    "listener_prob", "listener_logprob", "literal_prob", "prior_prob", "p_useful", "plan_length",
    "literal_match", "parse_failed", "word_overlap", "overlap_frac", "type_handled", "touched",
    "listener_top", "listener_ratio",
    "expected_success", "pick_expected", "expected_gap", "expected_known", "goal_top", "goal_entropy",
    "heard_goal_top",
)
N_FEATURES = len(FEATURE_NAMES)
#: The value a stage writes for a feature it cannot compute.
FEATURE_NEUTRAL: dict[str, float] = {
    "listener_prob": 0.0, "listener_logprob": math.log(1e-6), "literal_prob": 0.0, "prior_prob": 0.0,
    "p_useful": 0.5, "plan_length": 4.0, "literal_match": 0.0, "parse_failed": 0.0, "word_overlap": 0.0,
    "overlap_frac": 0.0, "type_handled": 0.0, "touched": 0.0, "listener_top": 0.0, "listener_ratio": 0.0,
    "expected_success": 0.0, "pick_expected": 0.0, "expected_gap": 0.0, "expected_known": 0.0, "goal_top": 0.0,
    "goal_entropy": 0.0, "heard_goal_top": 0.0,
}
#: The features of an older weights file are a prefix of FEATURE_NAMES (v1-v4: the first 14).
EPISODE_FEATURES = ("pick_expected", "expected_gap", "expected_known", "goal_top", "goal_entropy",
                    "heard_goal_top")
assert tuple(FEATURE_NEUTRAL) == FEATURE_NAMES

# -- words of the benchmark's surface language ---------------------------------------------------------------------
#: State words as the benchmark writes them (spec section 5, step 7): key → (word when True, word when False).
STATE_WORDS: dict[str, tuple[str, str]] = {
    "dusty": ("dusty", "clean"), "stained": ("stained", "clean"), "open": ("open", "closed"),
    "cooked": ("cooked", "uncooked"), "frozen": ("frozen", "unfrozen"), "sliced": ("sliced", "unsliced"),
    "soaked": ("soaked", "not soaked"), "toggled": ("toggled-off", "toggled-on"),
}
CLASS_WORDS = ("location", "receptacle", "food", "tool", "thing")
COLOUR_WORDS = ("red", "green", "blue")
SIZE_WORDS = ("large", "small")
#: Words that carry no information about which object is meant (openings, articles, pronouns).
FUNCTION_WORDS = frozenset("""
please can could would will you hand bring give pass get fetch grab me over the a an that this it one
in on of from to is are which with and i need want like d s some
""".split())


@dataclass(frozen=True)
class Candidate:
    """One object proposed by the symbolic stages."""

    name: str
    description_tokens: list[str]
    features: np.ndarray  # shape (N_FEATURES,), order FEATURE_NAMES

    def __post_init__(self):
        f = np.asarray(self.features, dtype=np.float32)
        if f.shape != (N_FEATURES,):
            raise ValueError(f"candidate {self.name!r}: features must have shape ({N_FEATURES},) in the order "
                             f"{FEATURE_NAMES}, got {f.shape}")
        if not np.all(np.isfinite(f)):
            raise ValueError(f"candidate {self.name!r}: features must be finite, got {f.tolist()}")
        object.__setattr__(self, "features", f)


@dataclass(frozen=True)
class RerankExample:
    """A sentence, the candidates to rank, and (training data only) the index of a right candidate.

    `positives` lists every right candidate (every member of A(m) among the candidates); it defaults to
    ``(label,)``. Training maximises the probability of the set, so which member `label` names does not matter.
    """

    sentence: str
    candidates: list[Candidate]
    label: int | None = None
    positives: tuple[int, ...] = ()
    episode: str = ""  # where it came from (file name), for reports
    level: int | None = None  # the episode's hardness level (training/evaluation data only), for reports

    def __post_init__(self):
        if not self.candidates:
            raise ValueError(f"{self.episode or 'example'}: no candidates")
        n = len(self.candidates)
        pos = tuple(self.positives) or ((self.label,) if self.label is not None else ())
        for i in pos:
            if not 0 <= int(i) < n:
                raise ValueError(f"{self.episode or 'example'}: label {i} out of range for {n} candidates")
        if self.label is not None and self.label not in pos:
            raise ValueError(f"{self.episode or 'example'}: label {self.label} not among positives {pos}")
        object.__setattr__(self, "positives", tuple(int(i) for i in pos))

    @property
    def names(self) -> list[str]:
        return [c.name for c in self.candidates]

    def feature_matrix(self) -> np.ndarray:
        return np.stack([c.features for c in self.candidates])


# -- descriptions --------------------------------------------------------------------------------------------------
def words(text: str) -> list[str]:
    """Lower-case word split of a sentence: punctuation (.,;:!?()'") separates words; '_' and '-' stay inside."""
    out = []
    for ch in ".,;:!?()'\"":
        text = text.replace(ch, " ")
    for w in text.lower().split():
        out.append(w)
    return out


def content_words(text_or_words: str | Sequence[str]) -> list[str]:
    ws = words(text_or_words) if isinstance(text_or_words, str) else list(text_or_words)
    return [w for w in ws if w not in FUNCTION_WORDS]


def _state_tokens(states: Mapping) -> list[str]:
    out: list[str] = []
    for key, (yes, no) in STATE_WORDS.items():
        if key in states and isinstance(states[key], bool):
            out.extend((yes if states[key] else no).split())
    for key in ("color", "size"):
        v = states.get(key)
        if isinstance(v, str):
            out.append(v.lower())
    return out


def describe_object(world: World, name: str) -> list[str]:
    """The object's description tokens: class, subclass, type, its state words, then where it is
    (`in`/`on`, the direct container's state words, its type and, for a receptacle, its index).

    >>> # e.g. ['thing', 'paper_product', 'book', 'dusty', 'in', 'large', 'red', 'box', '1']
    """
    o = world[name]
    toks = [o.cls.lower(), o.subclass.lower(), o.type.lower()]
    toks += _state_tokens(o.states)
    if o.container is not None and o.container in world:
        c = world[o.container]
        toks.append("in" if o.relation == "inside" else "on")
        if not c.is_location:
            toks += [v.lower() for k in ("size", "color") if isinstance(v := c.states.get(k), str)]
        toks.append(c.type.lower())
        if not c.is_location and c.index is not None:
            toks.append(str(c.index))
    return toks


def handled(observation) -> tuple[set[str], set[str]]:
    """(types the human picked up, objects the human picked up or put) from the observed actions."""
    types: set[str] = set()
    touched: set[str] = set()
    world = observation.world
    for a in observation.actions:
        if a.verb in ("pick", "put"):
            touched.add(a.target)
            if a.verb == "pick" and a.target in world:
                types.add(world[a.target].type)
    return types, touched


def estimate_plan_length(world: World, name: str) -> int:
    """The expert script's length for this object (spec section 3): move, open the location if closed, open a
    closed openable receptacle around it, pick up, move to human, give. A placeholder for the real planner's
    `plan_lengths`."""
    steps = 4
    chain = world.chain(name)
    if not chain:
        return steps
    loc = world[chain[-1]]
    if loc.is_location and loc.openable and not loc.is_open:
        steps += 1
    direct = world[chain[0]]
    if not direct.is_location and direct.openable and not direct.is_open:
        steps += 1
    return steps


def candidate_from_object(observation, name: str, *, listener_prob: float | None = None,
                          literal_prob: float | None = None, prior_prob: float | None = None,
                          p_useful: float | None = None, plan_length: float | None = None,
                          literal_match: float | None = None, parse_failed: bool = False,
                          listener_top: float | None = None, listener_ratio: float | None = None,
                          expected_success: float | None = None, context: Mapping[str, float] | None = None,
                          _handled: tuple[set[str], set[str]] | None = None,
                          _sentence_words: list[str] | None = None) -> Candidate:
    """Build a Candidate for object `name` of the observation's world. Pass the symbolic stages' numbers you have;
    the rest take `FEATURE_NEUTRAL` values (plan length: `estimate_plan_length`). The generic features (word
    overlap, type handled, touched) are computed here from the observation alone. `context`: episode-level
    features (names in `EPISODE_FEATURES`, e.g. from `decision_features`), the same for every candidate."""
    world = observation.world
    desc = describe_object(world, name)
    cw = _sentence_words if _sentence_words is not None else content_words(observation.sentence)
    dset = set(desc)
    overlap = sum(1 for w in set(cw) if w in dset)
    types, touched = _handled if _handled is not None else handled(observation)
    f = np.array([FEATURE_NEUTRAL[n] for n in FEATURE_NAMES], dtype=np.float64)
    if listener_prob is not None:
        f[F_LISTENER_PROB] = listener_prob
        f[F_LISTENER_LOGPROB] = math.log(max(float(listener_prob), 1e-6))
    if literal_prob is not None:
        f[F_LITERAL_PROB] = literal_prob
    if prior_prob is not None:
        f[F_PRIOR_PROB] = prior_prob
    if p_useful is not None:
        f[F_P_USEFUL] = p_useful
    f[F_PLAN_LENGTH] = plan_length if plan_length is not None else estimate_plan_length(world, name)
    if literal_match is not None:
        f[F_LITERAL] = literal_match
    f[F_PARSE_FAILED] = float(bool(parse_failed))
    if listener_top is not None:
        f[F_LISTENER_TOP] = listener_top
    if listener_ratio is not None:
        f[F_LISTENER_RATIO] = listener_ratio
    if expected_success is not None:
        f[F_EXPECTED] = expected_success
    for key, v in (context or {}).items():
        if key not in EPISODE_FEATURES:
            raise ValueError(f"candidate {name!r}: {key!r} is not an episode-level feature {EPISODE_FEATURES}")
        f[FEATURE_NAMES.index(key)] = float(v)
    f[F_WORD_OVERLAP] = overlap
    f[F_OVERLAP_FRAC] = overlap / len(set(cw)) if cw else 0.0
    f[F_TYPE_HANDLED] = float(world[name].type in types)
    f[F_TOUCHED] = float(name in touched)
    return Candidate(name, desc, f)


def candidates_for(observation, names: Iterable[str], *, parse_failed: bool = False,
                   context: Mapping[str, float] | None = None, **per_name: Mapping[str, float] | None) -> list[Candidate]:
    """Candidates for several objects; keyword arguments map a feature argument of `candidate_from_object`
    (listener_prob, literal_prob, prior_prob, p_useful, plan_length, literal_match, listener_top, listener_ratio,
    expected_success) to a dict name → value (a name missing from a dict gets the neutral value); `context` holds
    the episode-level features, the same for every candidate."""
    hd = handled(observation)
    cw = content_words(observation.sentence)
    out = []
    for n in names:
        kw = {k: float(v[n]) for k, v in per_name.items() if v is not None and n in v}
        out.append(candidate_from_object(observation, n, parse_failed=parse_failed, context=context, _handled=hd,
                                         _sentence_words=cw, **kw))
    return out


def candidates_from_listener(observation, result, *, p_useful: Mapping[str, float] | None = None,
                             plan_lengths: Mapping[str, float] | None = None, k: int = 8,
                             parse_failed: bool | None = None, first: str | None = None,
                             expected: Mapping[str, float] | None = None,
                             context: Mapping[str, float] | None = None) -> list[Candidate]:
    """The seam to the fiser agent: the listener's top-`k` objects as Candidates, with every symbolic feature.

    `result` is a `symbolic_fiser.language.ListenerResult` (read duck-typed: ``names``, ``pragmatic``,
    ``literal``, ``prior``, ``in_utterance``, ``mode``); `p_useful` from ``GoalPosterior.useful_objects()``;
    `plan_lengths` from ``planning.bfs.plan_lengths``. Order: pragmatic, then literal, then prior probability
    (the listener's own table order), objects with all three 0 left out; the first candidate is the listener's
    choice. `parse_failed` defaults to "the listener did not find the sentence among its utterances"
    (``result.mode != 'pragmatic'``); pass True when the sentence did not parse and the agent fell back to an
    uninformative reading. `first`: the agent's own choice (e.g. fiser's nearest of the near-ties), put first.
    `expected` (name → fiser's expected success E(o)) and `context` (episode-level features): see
    `decision_features`, which reads both from the fiser agent's ``Decision.info``.
    """
    prag = np.asarray(result.pragmatic, dtype=float)
    lit = np.asarray(result.literal, dtype=float)
    prior = np.asarray(result.prior, dtype=float)
    ranked = order(prag, np.arange(len(prag)), -snap(lit), -snap(prior))  # ranking.TOL; ties: world order
    chosen = [int(i) for i in ranked if prag[i] > 0 or lit[i] > 0 or prior[i] > 0][:k]
    if first is not None and first in result.names:
        j = list(result.names).index(first)
        chosen = [j] + [i for i in chosen if i != j][:k - 1]
    names = [result.names[i] for i in chosen]
    top = prag[chosen].max() if chosen else 0.0
    if parse_failed is None:
        parse_failed = getattr(result, "mode", "pragmatic") != "pragmatic"
    return candidates_for(
        observation, names, parse_failed=bool(parse_failed),
        listener_prob={result.names[i]: prag[i] for i in chosen},
        literal_prob={result.names[i]: lit[i] for i in chosen},
        prior_prob={result.names[i]: prior[i] for i in chosen},
        literal_match={result.names[i]: float(result.in_utterance[i]) for i in chosen},
        listener_top={n: float(j == 0) for j, n in enumerate(names)},
        listener_ratio={result.names[i]: (prag[i] / top if top > 0 else 0.0) for i in chosen},
        p_useful=p_useful, plan_length=plan_lengths, expected_success=expected, context=context)


def entropy(ps: Sequence[float]) -> float:
    """Entropy (nats) of the distribution proportional to the positive values of `ps` (0 when there are none)."""
    z = float(sum(p for p in ps if p > 0))
    if z <= 0:
        return 0.0
    return float(-sum((p / z) * math.log(p / z) for p in ps if p > 0))


def decision_features(info: Mapping | None, first: str | None) -> tuple[dict[str, float], dict[str, float]]:
    """What the fiser agent's ``Decision.info`` says about its own certainty, as reranker features:
    (name → expected success E(o) for the objects its decision rule reports, episode-level context).

    E(o) comes from ``info["decision"]["near_ties"]`` (the expected-success rule's top objects, with ``value``;
    its fall-back rule reports none: then ``expected_known`` is 0 and every value 0). `first` is fiser's pick.
    The goal figures come from ``info["plan"]["top_goals"]`` (P(g | actions), top 5; the entropy counts the
    rest of the mass as one more outcome) and ``info["task"]["top_goals"]`` (P(g | actions, sentence))."""
    info = info or {}
    ties = [r for r in (info.get("decision") or {}).get("near_ties") or [] if "value" in r]
    expected = {str(r["object"]): float(r["value"]) for r in ties}
    ctx = {k: FEATURE_NEUTRAL[k] for k in EPISODE_FEATURES}
    if ties:
        ctx["expected_known"] = 1.0
        pick = expected.get(first, 0.0) if first is not None else 0.0
        others = [v for n, v in expected.items() if n != first]
        ctx["pick_expected"] = pick
        ctx["expected_gap"] = pick - max(others) if others else pick
    plan_ps = [float(g["p"]) for g in (info.get("plan") or {}).get("top_goals") or []]
    if plan_ps:
        ctx["goal_top"] = max(plan_ps)
        rest = max(0.0, 1.0 - sum(plan_ps))
        ctx["goal_entropy"] = entropy(plan_ps + [rest])
    heard = [float(g["p"]) for g in (info.get("task") or {}).get("top_goals") or []]
    if heard:
        ctx["heard_goal_top"] = max(heard)
    return expected, ctx
