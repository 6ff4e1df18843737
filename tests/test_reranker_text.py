"""Reranker text side: tokenizer robustness to typos, paraphrase determinism and tables."""
import json
import random

import numpy as np
import pytest

from conftest import SHARED
from symbolic_fiser.language.reranker.paraphrase import (CATEGORY_SYNONYMS, STATE_SYNONYMS, paraphrase, typo)
from symbolic_fiser.language.reranker.tokenizer import BASE_WORDS, SPECIALS, Tokenizer, edit_distance_at_most_one


def test_vocabulary_from_domain_words():
    tok = Tokenizer.build(["book", "paper_product", "dusty", "book"])
    assert tok.vocab[:4] == SPECIALS
    assert "book" in tok.index and "paper_product" in tok.index
    assert tok.vocab.count("dusty") == 1 and set(BASE_WORDS) <= set(tok.vocab)
    assert tok.lookup("bokk")[0] == tok.index["[UNK]"]
    with pytest.raises(ValueError):
        Tokenizer(["book"])


def test_domain_vocabulary():
    from symbolic_fiser.language.reranker.tokenizer import domain_words
    ws = domain_words()
    assert {"carving_knife", "paper_product", "thing", "refrigerator", "box"} <= set(ws)
    tok = Tokenizer.build(ws)
    assert tok.lookup("carving_knife")[0] != tok.index["[UNK]"]


def test_typo_shares_hashed_ngrams_with_the_original():
    tok = Tokenizer.build(["refrigerator", "notebook", "newspaper", "cabinet"])
    rng = random.Random(0)
    for word in ("refrigerator", "notebook", "newspaper", "cabinet", "electrical_device", "dusty"):
        orig = set(tok.lookup(word)[1])
        for _ in range(20):
            t = typo(word, rng)
            if t == word:
                continue
            shared = len(orig & set(tok.lookup(t)[1])) / len(orig)
            assert shared >= 0.3, (word, t, shared)
            assert tok.similar(word, t), (word, t)  # the match flag sees a typo as "a typo apart"
        # and an unrelated word shares little
        assert len(orig & set(tok.lookup("zebra")[1])) / len(orig) < 0.2
    assert not tok.similar("box", "bow") and not tok.similar("cabinet", "carrot")


def test_typo_lands_near_the_original_in_embedding_space():
    tok = Tokenizer.build(["notebook", "newspaper", "painting"])
    rng = np.random.default_rng(0)
    E = rng.normal(size=(tok.n_buckets, 32))

    def vec(w):
        return E[list(tok.lookup(w)[1])].mean(0)

    def cos(a, b):
        return float(a @ b / np.linalg.norm(a) / np.linalg.norm(b))

    assert cos(vec("notebook"), vec("notbeook")) > cos(vec("notebook"), vec("painting")) + 0.3


def test_edit_distance_at_most_one():
    for a, b in [("dusty", "dsuty"), ("dusty", "dusy"), ("dusty", "dussty"), ("dusty", "dustu"), ("x", "x")]:
        assert edit_distance_at_most_one(a, b) and edit_distance_at_most_one(b, a)
    for a, b in [("dusty", "sdtuy"), ("dusty", "du"), ("dusty", "misty")]:
        assert not edit_distance_at_most_one(a, b)


SENTENCES = ["Please give me the dusty book in the box.", "Can you hand me that.", "Bring me the open, blue one.",
             "Give me the one in the large red box (box 1).", "Hand me the not soaked electrical_device on the table.",
             "Bring me the toggled-off, small tool."]


def test_paraphrase_is_deterministic_and_varied():
    for s in SENTENCES:
        a = [paraphrase(s, random.Random(7)) for _ in range(2)]
        assert a[0] == a[1]
        assert paraphrase(s, 7) == a[0]
        rng1, rng2 = random.Random(3), random.Random(3)
        assert [paraphrase(s, rng1) for _ in range(5)] == [paraphrase(s, rng2) for _ in range(5)]
        many = {paraphrase(s, random.Random(k)) for k in range(30)}
        assert len(many) >= 10, s  # it does change things
        for p in many:
            assert p[0].isupper() and p[-1] in ".?"


def test_paraphrase_keeps_the_information_words_up_to_synonyms_and_typos():
    s = "Please give me the dusty book in the box."
    ok = {"dusty", "book", "box"} | set(STATE_SYNONYMS["dusty"]) | set(CATEGORY_SYNONYMS["book"])
    tok = Tokenizer.build([])
    for k in range(40):
        ws = paraphrase(s, random.Random(k), typo_rate=0.0).lower().rstrip(".?").replace(",", " ").split()
        assert any(w in ok for w in ws), ws
        assert "box" in ws
        wt = paraphrase(s, random.Random(k), typo_rate=1.0, max_typos=1).lower().rstrip(".?").replace(",", " ").split()
        assert len(wt) == len(ws)  # a typo changes one word's spelling, never the word count
        assert sum(a != b for a, b in zip(ws, wt)) <= 1
        assert all(a == b or tok.similar(a, b) for a, b in zip(ws, wt))


def test_synonyms_never_name_another_type():
    path = SHARED / "reference" / "handmethat" / "hierarchy.json"
    if not path.is_file():
        pytest.skip("taxonomy reference not present")
    h = json.loads(path.read_text())
    ancestors = {c.lower(): {c.lower()} for c in h}  # name -> itself and its class/subclass
    for c, subs in h.items():
        for s, ts in subs.items():
            ancestors.setdefault(s, set()).update({s, c.lower()})
            for t in ts:
                ancestors.setdefault(t, set()).update({t, s, c.lower()})
    for key, syns in CATEGORY_SYNONYMS.items():
        assert key in ancestors, key
        for syn in syns:
            for w in syn.split():
                # a synonym's word may name the key itself, one of its parts, or one of its ancestors, never
                # another type, subclass or class
                assert w not in ancestors or w in ancestors[key] or w in key.split("_"), (key, syn)
