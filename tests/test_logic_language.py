"""Goal language: grammar, name checks, printer round trip, error messages, fuzz."""
import random

import pytest

from symbolic_fiser.logic import (GoalSyntaxError, format_formula, format_template, format_templates,
                                  load_domain, parse_formula, parse_templates)
from symbolic_fiser.logic.formula import (AnyObject, And, Cat, Implies, Loc, Member, Not, ObjConst, ObjSlot, Or,
                                          Place, Quant, Slot, State, Value, Var)
from symbolic_fiser.logic.shapes import subgoal_patterns

SPEC_IDS = [2, 3, 24, 25, 26, 30, 31, 32, 33, 35, 36, 46, 52, 53, 54, 55, 56, 57, 58, 60, 62, 63, 64, 65, 66]


@pytest.fixture(scope="module")
def domain():
    return load_domain()


@pytest.fixture(scope="module")
def source(domain):
    from pathlib import Path
    return Path(domain.path, "templates.goals").read_text()


def test_the_25_templates_with_ids_and_names(domain):
    assert [t.id for t in domain.templates] == SPEC_IDS
    names = {t.id: t.name for t in domain.templates}
    assert names[2] == "boxing books up for storage"
    assert names[60] == "serving hors d'oeuvres"
    assert names[66] == "throwing away leftovers"
    assert all(domain.patterns[t.id] for t in domain.templates)


def test_template_shapes_follow_the_spec(domain):
    pats = domain.patterns
    # 24: two cutlery slots into two different buckets, a flavorer into some bucket
    p24 = pats[24]
    assert [p.subject for p in p24] == [Slot("cutlery", 0), Slot("cutlery", 1), Slot("flavorer")]
    assert [p.target for p in p24[:2]] == [ObjSlot("bucket", "a"), ObjSlot("bucket", "b")]
    assert p24[2].target is None and p24[2].target_type == "bucket"
    # 30: one electrical_device type (same index) onto three locations, existential
    assert {p.quantifier for p in pats[30]} == {"exists"}
    assert {p.subject for p in pats[30]} == {Slot("electrical_device", 0)}
    assert [p.target for p in pats[30]] == [Loc("table"), Loc("countertop"), Loc("sofa")]
    # 54: a closed box
    (p54,) = pats[54]
    assert p54.target_closed and p54.target_type == "box" and p54.subject == Slot("plaything")
    # 35: 4 sub-goals, three boxes and all boxes onto the floor
    assert [p.relation for p in pats[35]] == ["inside"] * 3 + ["ontop"]
    # sub-goal counts of spec section 4
    counts = {t.id: len(pats[t.id]) for t in domain.templates}  # the default goal space: v2
    assert counts == {2: 1, 3: 1, 24: 3, 25: 3, 26: 1, 30: 3, 31: 1, 32: 3, 33: 1, 35: 4, 36: 2, 46: 2, 52: 3,
                      53: 3, 54: 1, 55: 1, 56: 2, 57: 4, 58: 1, 60: 4, 62: 2, 63: 4, 64: 4, 65: 3, 66: 1}


def test_taxonomy_and_locations(domain):
    assert domain.classes == ("LOCATION", "RECEPTACLE", "FOOD", "TOOL", "THING")
    assert len(domain.types) == 155
    assert domain.type_subclass["knife"] == "cutlery" and domain.subclass_class["cutlery"] == "TOOL"
    assert domain.class_of("apple") == "FOOD"
    assert len(domain.locations) == 16
    assert domain.locations["cabinet"] == "inside" and domain.locations["table"] == "ontop"
    assert "openable" in domain.location_abilities["refrigerator"]
    assert domain.states["open"] == () and domain.states["color"] == ("red", "green", "blue")


def test_all_kinds_of_atoms_and_connectives(domain):
    f = parse_formula("forall x: object. (class(x, FOOD) and subclass(x, fruit) and type(x, apple) "
                      "implies (dusty(x) or not color(x, red)) and ontop(x, table))", domain)
    assert isinstance(f, Quant) and f.category == AnyObject()
    imp = f.body
    assert isinstance(imp, Implies)
    assert imp.left == And((Member("class", Var("x"), Cat("class", "FOOD")),
                            Member("subclass", Var("x"), Cat("subclass", "fruit")),
                            Member("type", Var("x"), Cat("type", "apple"))))
    assert imp.right == And((Or((State("dusty", Var("x")), Not(State("color", Var("x"), Value("red"))))),
                             Place("ontop", Var("x"), Loc("table"))))
    g = parse_formula("exists y: bucket. (forall x: [cutlery]1. inside(x, bucket#a) and ontop(bucket#2, y))",
                      domain)
    assert g == Quant("exists", "y", Cat("type", "bucket"),
                      And((Quant("forall", "x", Slot("cutlery", 1), Place("inside", Var("x"), ObjSlot("bucket", "a"))),
                           Place("ontop", ObjConst("bucket#2"), Var("y")))))
    # category levels in quantifiers
    assert parse_formula("exists x: FOOD. open(x)", domain).category == Cat("class", "FOOD")
    assert parse_formula("exists x: fruit. open(x)", domain).category == Cat("subclass", "fruit")
    assert parse_formula("exists x: apple. open(x)", domain).category == Cat("type", "apple")


def test_implies_is_right_associative_and_quantifier_body_is_tight(domain):
    f = parse_formula("open(table) implies dusty(table) implies stained(table)", domain)
    assert isinstance(f, Implies) and isinstance(f.right, Implies)
    g = parse_formula("forall x: apple. dusty(x) and open(table)", domain)
    assert isinstance(g, And) and isinstance(g.parts[0], Quant)


def test_round_trip_every_template(domain, source):
    for t in domain.templates:
        text = format_template(t)
        (again,) = parse_templates(text, domain)
        assert again == t, text
        assert format_template(again) == text
    # the whole file too
    assert parse_templates(format_templates(domain.templates), domain) == list(domain.templates)


def test_round_trip_tricky_precedence(domain):
    for text in ["not (open(table) and dusty(table))", "(open(table) implies dusty(table)) implies open(sink)",
                 "open(table) or dusty(table) and open(sink)", "(open(table) or dusty(table)) and open(sink)",
                 "forall x: object. (type(x, [fruit]2) implies not inside(x, sink))",
                 "not forall x: apple. not not dusty(x)",
                 "exists y: box. (not open(y) and forall x: [plaything]. inside(x, y))"]:
        f = parse_formula(text, domain)
        assert parse_formula(format_formula(f), domain) == f, text


@pytest.mark.parametrize("text,line,col,words", [
    ('template 3 "x":\n    forall x: [building_material]. ontop(x, floor)\n', 2, 16, "building_materials"),
    ('template 3 "x":\n    forall x: [building_materials]. ontopp(x, floor)\n', 2, 37, "ontop"),
    ('template 3 "x":\n    forall x: plywod. ontop(x, floor)\n', 2, 15, "plywood"),
    ('template 3 "x":\n    forall x: [box]. ontop(x, flor)\n', 2, 31, "floor"),
    ('template 3 "x":\n    forall x: [box]. ontop(y, floor)\n', 2, 28, "not a bound variable"),
    ('template 3 "x":\n    forall x: [box]. ontop(x, buckt#a)\n', 2, 31, "bucket"),
    ('template 3 "x":\n    forall x: [box]. ontop(x floor)\n', 2, 30, "','"),
    ('template 3 "x":\n    forall x: [box] ontop(x, floor)\n', 2, 21, "'.'"),
    ('template 3 "x":\n    forall x: [box]. ontop(x, floor) and\n', 2, 41, "'not'"),
    ('template 3 "x":\n    forall x: [box]. color(x, purple)\n', 2, 31, "red"),
    ('template 3 "x":\n    forall x: [box]. open(x, floor)\n', 2, 22, "open(_)"),
    ('template 3 "x":\n    forall x: [box]. ontop(x, floor)\ntemplate 3 "y":\n    open(sink)\n', 3, 10, "used twice"),
    ('template 3 "x":\n    forall x: [box]. ontop(x, floor) ~\n', 2, 38, "unexpected character"),
])
def test_errors_name_file_line_column_and_expected(domain, text, line, col, words):
    with pytest.raises(GoalSyntaxError) as ei:
        parse_templates(text, domain, source="my.goals")
    e = ei.value
    assert (e.source, e.line, e.column) == ("my.goals", line, col), str(e)
    msg = str(e)
    assert msg.startswith(f"my.goals:{line}:{col}: ")
    assert words in msg
    lines = msg.splitlines()
    # the offending line, then a caret under the column
    assert lines[1] == "    " + (text.splitlines() + [""])[line - 1]
    assert lines[2] == "    " + " " * (col - 1) + "^"
    assert e.expected, "says what was expected"


def test_not_a_subgoal_shape_is_an_error(domain):
    with pytest.raises(GoalSyntaxError) as ei:
        domain.with_templates('template 9 "odd":\n    forall x: [box]. ontop(x, floor) and (open(sink) or dusty(sink))\n',
                              source="odd.goals")
    assert ei.value.line == 2 and ei.value.column == 43 and "not a sub-goal" in str(ei.value)


MUTATION_ALPHABET = list("()[].:,#_ \n\"0123456789abcxyz") + ["forall", "exists", "and", "or", "not", "implies",
                                                               "template", "inside", "ontop", "open", "object"]


def _mutate(rng: random.Random, text: str) -> str:
    for _ in range(rng.randint(1, 3)):
        i = rng.randrange(len(text) + 1)
        op = rng.random()
        if op < 0.35 and text:
            j = min(len(text), i + rng.randint(1, 6))
            text = text[:i] + text[j:]
        elif op < 0.7:
            text = text[:i] + rng.choice(MUTATION_ALPHABET) + text[i:]
        elif text:  # swap two chunks
            j = rng.randrange(len(text) + 1)
            a, b = sorted((i, j))
            text = text[:a] + text[b:b + 3] + text[a + 3:b] + text[a:a + 3] + text[b + 3:]
    return text


def test_fuzz_mutations_give_a_goal_syntax_error_or_parse(domain, source):
    rng = random.Random(20261214)
    templates = [format_template(t) for t in domain.templates]
    ok = bad = 0
    for _ in range(1500):
        text = _mutate(rng, rng.choice(templates) if rng.random() < 0.8 else source)
        try:
            d = domain.with_templates(text, source="fuzz.goals")
            for t in d.templates:  # what parses also prints and parses back
                assert parse_templates(format_template(t), d)[0] == t
            ok += 1
        except GoalSyntaxError as e:
            assert e.source == "fuzz.goals"
            assert e.line is not None and e.column is not None, str(e)
            assert "^" in str(e)
            bad += 1
    assert ok > 50 and bad > 500  # both outcomes occur
