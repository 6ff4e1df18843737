"""Expected scores of acting now and of asking, under a belief over meanings (docs/game.md, "The asking robot").

The game's reward: each step −1, a question −10 ("can you say it clearly" −30), the step that hands over an
object of A(m) +100 and ends the game; the game also ends at the step limit.

* **Acting now** (`act_values`): hand over objects one after another in the best order, each try's plan length
  from where the robot is (the first from where it stands, the next ones from the human), until one is in A(m),
  stopping where going on is expected to lose, and never past the step limit. The order is greedy: next the
  object with the highest P(o ∈ A(m) | the tries so far failed) per step of its plan. With s_k the probability
  that try k is the first right one, r_k that try k is made, and ℓ_k its plan length, the value is U_1 of
  U_k = max(0, −r_k ℓ_k + 100 s_k + U_{k+1}) (0 = stop there).
* **Asking q** (`evaluate`): −cost(q) + Σ_a P(a) · V(belief | a), with V = max(acting now, asking again) down to
  a fixed depth (after the last question the robot acts). P(a) is the belief's mass on the meanings whose
  answer is a.

Every belief of the search is one row of one batch: `act_values` runs the greedy order on all rows at once
(rows × meanings × objects, numpy).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...game.answers import question_cost
from ...ranking import TOL, snap

REWARD = 100.0
#: questions asked in a row before acting, in the valuation (the robot re-decides after each answer)
DEPTH = 2
#: the search's size: a level of questions is not expanded when it would bring the beliefs holding more than one
#: meaning past this many (no belief of the choice set came near: at most 51 at the start; only the broad
#: fallback belief, thousands of meanings, is cut to one question)
MAX_NODES = 1000
INF = float("inf")


def act_values(W: np.ndarray, E: np.ndarray, first_len: np.ndarray, next_len: np.ndarray,
               budget: np.ndarray, reward: float = REWARD) -> tuple[np.ndarray, np.ndarray]:
    """Expected score of handing over now, per belief row: `W` (B × M weights, any scale), `E` (M × N: o ∈ A(m)),
    plan lengths per object of the first try (`first_len`) and of the later ones (`next_len`; inf: no plan),
    the steps left per row (`budget`). Returns (values (B,), the first object per row (B,), −1 for "stop").
    A row with one meaning is valued directly (its shortest hand-over: what the greedy order gives)."""
    W = np.asarray(W, dtype=np.float64)
    B = W.shape[0]
    budget = np.asarray(budget, dtype=np.float64).reshape(-1) * np.ones(B)
    held = W > 0
    one = held.sum(axis=1) == 1
    U, first = np.zeros(B), np.full(B, -1)
    if one.any():
        m = held[one].argmax(axis=1)
        lens = np.where(np.asarray(E, dtype=bool)[m], first_len[None, :], INF)  # rows × N
        lens = np.where(lens <= budget[one][:, None], lens, INF)
        best = lens.argmin(axis=1)  # the shortest: the first object among equals
        ell = lens[np.arange(len(m)), best]
        go = np.isfinite(ell) & (reward - np.where(np.isfinite(ell), ell, 0) > TOL * reward)
        U[one] = np.where(go, reward - np.where(go, ell, 0), 0.0)
        first[one] = np.where(go, best, -1)
    rest = ~one
    if rest.any():
        U[rest], first[rest] = _act_dense(W[rest], E, first_len, next_len, budget[rest], reward)
    return U, first


def _act_dense(W, E, first_len, next_len, budget, reward):
    """`act_values` by the greedy order on every row at once (rows × meanings × objects)."""
    B, M = W.shape
    total = W.sum(axis=1)
    live = total > 0
    Wn = np.where(live[:, None], W / np.where(live, total, 1.0)[:, None], 0.0)
    Ef = np.asarray(E, dtype=np.float64)
    budget = np.asarray(budget, dtype=np.float64).reshape(-1) * np.ones(B)
    used = np.zeros(B)
    terms, firsts = [], None
    alive = live.copy()
    k = 0
    while alive.any():
        lens = first_len if k == 0 else next_len
        mass = Wn @ Ef  # B × N: P(try k is right) for each object, unconditional
        ok = np.isfinite(lens)[None, :] & (mass > TOL) & alive[:, None]
        ok &= (used[:, None] + np.where(np.isfinite(lens), lens, 0)[None, :]) <= budget[:, None]
        score = np.where(ok, mass / np.where(np.isfinite(lens) & (lens > 0), lens, 1.0)[None, :], -1.0)
        # ratios within `ranking.TOL` of the row's best are ties: the first object (the table's world order)
        pick = (score >= score.max(axis=1, keepdims=True) - TOL).argmax(axis=1)
        has = ok[np.arange(B), pick]
        if k == 0:
            firsts = np.where(has, pick, -1)
        reach = np.where(has, Wn.sum(axis=1), 0.0)
        s = np.where(has, mass[np.arange(B), pick], 0.0)
        ell = np.where(has, lens[pick], 0.0)
        terms.append((reach, s, ell))
        used += ell
        Wn = np.where(has[:, None], Wn * (1.0 - Ef[:, pick].T), Wn)  # drop the meanings that held the object
        alive = has & (Wn.sum(axis=1) > TOL)
        k += 1
    U = np.zeros(B)
    go = np.zeros(B, dtype=bool)
    for reach, s, ell in reversed(terms):
        cont = -reach * ell + reward * s + U
        go = cont > TOL * reward  # the try is worth its steps (else stop here)
        U = np.where(go, cont, 0.0)
    if firsts is None:
        return U, np.full(B, -1)
    return U, np.where(go, firsts, -1)


@dataclass
class Node:
    """A belief of the search: the root's meanings in `support` (the root's weights there, renormalised)."""

    support: np.ndarray  # bool (M,)
    budget: int
    depth: int
    children: dict = field(default_factory=dict)  # question -> [(P(a), answer key, node)]


@dataclass
class Valuation:
    """The root's values: acting now, each question weighed, and the choice."""

    act: float  # expected score of handing over now
    first: int  # the object (column of the table) handed over first when acting, -1: stop
    questions: dict[str, float]  # question -> expected score of asking it (informative questions only)
    uninformative: list[str]  # questions with one possible answer under the belief
    choice: str | None  # the question to ask, or None: act

    @property
    def best(self) -> float:
        return max([self.act, *self.questions.values()])


def answer_mass(table, weights: np.ndarray) -> dict[str, list[tuple[float, int]]]:
    """Per question, (P(a), code) of each answer with mass under `weights` (any scale), for the questions with
    at least two such answers (the others teach nothing)."""
    idx = np.flatnonzero(weights > 0)
    if len(idx) < 2:
        return {}
    offsets, coded = table.stacked_codes
    w = weights[idx] / weights[idx].sum()
    p = np.bincount(coded[:, idx].ravel(), weights=np.tile(w, len(table.questions)), minlength=offsets[-1])
    out = {}
    for k, q in enumerate(table.questions):
        lo = offsets[k]
        codes = np.flatnonzero(p[lo:offsets[k + 1]] > TOL)
        if len(codes) > 1:
            out[q] = [(float(p[lo + c]), int(c)) for c in codes]
    return out


def evaluate(belief, first_len: np.ndarray, next_len: np.ndarray, budget: int, depth: int = DEPTH,
             reward: float = REWARD) -> Valuation:
    """Value acting now and every askable question (each answer followed by acting or asking again, down to
    `depth` questions), and choose: the question with the highest expected score if it beats acting now (by
    more than `ranking.TOL` on the probability scale), else act. Beliefs reached by different questions and
    answers with the same meanings left are one node."""
    table = belief.table
    w0 = np.asarray(belief.weights, dtype=np.float64)
    if not w0.sum() > 0:  # nothing held possible: nothing to hand over, nothing to learn
        return Valuation(0.0, -1, {}, list(table.questions), None)
    root = Node(w0 > 0, budget, depth)
    nodes = [root]
    memo: dict[tuple, Node] = {}
    frontier = [root]
    many = 0  # beliefs of the search holding more than one meaning
    while frontier:
        nxt = []
        before = (len(nodes), dict(memo), many)
        cut = False
        for n in frontier:
            if cut or n.depth <= 0 or n.budget <= 1:
                continue
            w = np.where(n.support, w0, 0.0)
            for q, ans in answer_mass(table, w).items():
                codes = table.codes[q]
                kids = []
                for p, c in ans:
                    support = n.support & (codes == c)
                    key = (support.tobytes(), n.depth - 1)
                    child = memo.get(key)
                    if child is None:
                        child = memo[key] = Node(support, n.budget - 1, n.depth - 1)
                        nodes.append(child)
                        nxt.append(child)
                        many += int(support.sum()) > 1
                    kids.append((p, table.texts[q][c], child))
                n.children[q] = kids
            if many > MAX_NODES and n is not root:
                cut = True
        if cut:  # too many beliefs: the frontier's beliefs act instead of asking again
            del nodes[before[0]:]
            memo, many = before[1], before[2]
            for n in frontier:
                n.children = {}
            break
        frontier = nxt
    W = np.where(np.stack([n.support for n in nodes]), w0[None, :], 0.0)
    budgets = np.array([n.budget for n in nodes], dtype=np.float64)
    acts, firsts = act_values(W, table.extension, first_len, next_len, budgets, reward)
    value = {}
    for i in range(len(nodes) - 1, -1, -1):  # a node's children come after it
        n = nodes[i]
        best = acts[i]
        for q, kids in n.children.items():
            best = max(best, -question_cost(q) + sum(p * value[id(child)] for p, _, child in kids))
        value[id(n)] = best
    qv = {q: -question_cost(q) + sum(p * value[id(child)] for p, _, child in kids)
          for q, kids in root.children.items()}
    uninformative = [q for q in table.questions if q not in qv]
    act = float(acts[0])
    choice = None
    if qv:
        names = sorted(qv)
        vals = snap(np.array([qv[q] for q in names]) / reward)  # compared on the probability scale
        top = names[int(np.argmax(vals))]
        if qv[top] / reward > act / reward + TOL:
            choice = top
    return Valuation(act, int(firsts[0]), {q: float(v) for q, v in qv.items()}, uninformative, choice)
