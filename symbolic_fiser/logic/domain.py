"""A goal domain: taxonomy (class → subclass → type), locations, object states and goal templates.

A domain is a folder of plain-text files in the project's own formats (docs/goal-language.md):

  taxonomy.txt     CLASS  subclass  type type ...        (one line per subclass)
  locations.txt    name  inside|ontop  [openable] [toggleable]
  states.txt       state  bool | value value ...  ability
  templates.goals  the goal templates, in the goal language

`load_domain()` with no path loads the HandMeThat domain. Where it is looked for: the ``domains/handmethat``
folder of a source checkout (beside the ``symbolic_fiser`` package), else the copy shipped inside an installed
package (``symbolic_fiser/_domains/handmethat``, see pyproject.toml).
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from pathlib import Path
from typing import Mapping

from .errors import GoalSyntaxError
from .formula import Template
from .parser import parse_goal_file
from .shapes import Pattern, subgoal_patterns

PACKAGE_DIR = Path(__file__).resolve().parent.parent
DOMAIN_FILES = ("taxonomy.txt", "locations.txt", "states.txt", "templates.goals")


class DomainError(GoalSyntaxError):
    """A domain file that cannot be read (names the file and line)."""


def default_domain_path() -> Path:
    """The HandMeThat domain folder: a source checkout's ``domains/handmethat``, else the packaged copy."""
    candidates = [PACKAGE_DIR.parent / "domains" / "handmethat", PACKAGE_DIR / "_domains" / "handmethat"]
    for c in candidates:
        if (c / "templates.goals").is_file():
            return c
    raise DomainError("the HandMeThat domain is not found; looked in " + ", ".join(map(str, candidates)),
                      source=str(candidates[0]))


@dataclass(frozen=True, eq=False)  # compared and hashed by identity (usable as a cache key)
class Domain:
    name: str
    path: str | None
    classes: tuple[str, ...]
    subclass_class: Mapping[str, str]
    subclass_types: Mapping[str, tuple[str, ...]]
    locations: Mapping[str, str]  # name -> relation things have with it (inside | ontop)
    location_abilities: Mapping[str, tuple[str, ...]]
    states: Mapping[str, tuple[str, ...]]  # state -> its values (() = boolean)
    templates: tuple[Template, ...] = ()  # the templates of the goal space `space` (file order)
    patterns: Mapping[int, tuple[Pattern, ...]] = field(default_factory=dict, repr=False)  # of every template
    all_templates: tuple[Template, ...] = field(default=(), repr=False)  # every template of the file
    spaces: Mapping[str, tuple[int, ...]] = field(default_factory=dict, repr=False)  # declared: name -> ids
    space: str | None = None  # the goal space of `templates` (None: every template of the file)
    root: "Domain | None" = field(default=None, repr=False)  # the domain with every template (None: this one)

    def goal_space(self, name: str) -> "Domain":
        """This domain with `templates` = the templates of goal space `name`, in file order. A templates file
        names its spaces (``space v2: 2 3 24 ...``); the name "full" is every template of the file when the file
        does not declare it. HandMeThat: "v2" (the 25 pick-and-place templates, the default) and "full" (69)."""
        if name == self.space:
            return self
        return _space_cached(self.root or self, name)  # the same space of a domain is the same object

    @cached_property
    def type_subclass(self) -> dict[str, str]:
        return {t: s for s, ts in self.subclass_types.items() for t in ts}

    @property
    def types(self) -> tuple[str, ...]:
        return tuple(self.type_subclass)

    def class_of(self, name: str) -> str:
        """The class of a type or subclass."""
        sub = self.type_subclass.get(name, name)
        return self.subclass_class[sub]

    def template(self, template_id: int) -> Template:
        """A template of the domain's goal space by id (KeyError if the space has none)."""
        for t in self.templates:
            if t.id == int(template_id):
                return t
        raise KeyError(f"no template {template_id} in domain {self.name!r}"
                       + (f" (goal space {self.space!r})" if self.space else "") + "; ids: "
                       + ", ".join(str(t.id) for t in self.templates))

    def with_templates(self, text: str, source: str = "<templates>", space: str | None = None) -> "Domain":
        """This domain with its templates replaced by those of `text` (checked against the domain); `templates`
        is goal space `space`, by default the first space the text declares (every template if it declares
        none)."""
        templates, spaces = parse_goal_file(text, self, source=source)
        patterns = {t.id: subgoal_patterns(t.formula, source=source, text=text) for t in templates}
        full = Domain(self.name, self.path, self.classes, self.subclass_class, self.subclass_types,
                      self.locations, self.location_abilities, self.states, tuple(templates), patterns,
                      tuple(templates), spaces, None)
        if space is None:
            space = next(iter(spaces), None)
        return full if space is None else _space_cached(full, space)


FULL = "full"


def _with_space(domain: Domain, name: str) -> Domain:
    if name in domain.spaces:
        ids = set(domain.spaces[name])
    elif name == FULL:
        ids = {t.id for t in domain.all_templates}
    else:
        raise KeyError(f"no goal space {name!r} in domain {domain.name!r}; spaces: "
                       + ", ".join(dict.fromkeys([*domain.spaces, FULL])))
    templates = tuple(t for t in domain.all_templates if t.id in ids)
    return Domain(domain.name, domain.path, domain.classes, domain.subclass_class, domain.subclass_types,
                  domain.locations, domain.location_abilities, domain.states, templates, domain.patterns,
                  domain.all_templates, domain.spaces, name, domain.root or domain)


def _lines(path: Path):
    try:
        text = path.read_text()
    except OSError as e:
        raise DomainError(f"cannot read: {e.strerror or e}", source=str(path)) from None
    for i, raw in enumerate(text.splitlines(), 1):
        line = raw.split("#", 1)[0].strip()
        if line:
            yield i, line.split(), text


def _read_taxonomy(path: Path):
    classes: list[str] = []
    subclass_class: dict[str, str] = {}
    subclass_types: dict[str, tuple[str, ...]] = {}
    seen_types: dict[str, int] = {}
    for i, words, text in _lines(path):
        if len(words) < 3:
            raise DomainError("expected: CLASS subclass type [type ...]", source=str(path), text=text, line=i,
                              column=1, expected="CLASS subclass type ...")
        cls, sub, types = words[0], words[1], words[2:]
        if sub in subclass_class:
            raise DomainError(f"subclass {sub!r} is listed twice", source=str(path), text=text, line=i,
                              column=len(cls) + 2)
        for t in types:
            if t in seen_types:
                raise DomainError(f"type {t!r} is listed twice (first on line {seen_types[t]})", source=str(path),
                                  text=text, line=i, column=1)
            seen_types[t] = i
        if cls not in classes:
            classes.append(cls)
        subclass_class[sub] = cls
        subclass_types[sub] = tuple(types)
    return tuple(classes), subclass_class, subclass_types


def _read_locations(path: Path, type_subclass: Mapping[str, str]):
    locations: dict[str, str] = {}
    abilities: dict[str, tuple[str, ...]] = {}
    for i, words, text in _lines(path):
        if len(words) < 2 or words[1] not in ("inside", "ontop"):
            raise DomainError("expected: name inside|ontop [ability ...]", source=str(path), text=text, line=i,
                              column=1, expected="name inside|ontop [ability ...]")
        if words[0] not in type_subclass:
            raise DomainError(f"location {words[0]!r} is not a type of the taxonomy", source=str(path), text=text,
                              line=i, column=1)
        locations[words[0]] = words[1]
        abilities[words[0]] = tuple(words[2:])
    return locations, abilities


def _read_states(path: Path):
    states: dict[str, tuple[str, ...]] = {}
    for i, words, text in _lines(path):
        if len(words) < 3:
            raise DomainError("expected: state bool|values... ability", source=str(path), text=text, line=i,
                              column=1, expected="state bool ability | state value value ... ability")
        name, values = words[0], words[1:-1]
        states[name] = () if values == ["bool"] else tuple(values)
    return states


def load_domain(path: str | os.PathLike | None = None, space: str | None = None) -> Domain:
    """Load a domain folder (default: the packaged HandMeThat domain). Raises DomainError / GoalSyntaxError
    naming the file, line and column of anything it cannot read, including unknown names in the templates.

    `space`: the goal space of `Domain.templates` (HandMeThat: "v2", the default, or "full"); None: the first
    space the templates file declares. ``load_domain(space="full")`` is ``load_domain().goal_space("full")``.

    A domain is immutable, so loading the same unchanged folder again returns the same `Domain` (cached on the
    folder and its files' sizes and modification times): calling ``load_domain()`` per episode costs nothing."""
    folder = Path(path) if path is not None else default_domain_path()
    if not folder.is_dir():
        raise DomainError("not a domain folder", source=str(folder))
    missing = [f for f in DOMAIN_FILES if not (folder / f).is_file()]
    if missing:
        raise DomainError("missing domain file(s): " + ", ".join(missing), source=str(folder))
    stamp = tuple((st.st_size, st.st_mtime_ns) for st in ((folder / f).stat() for f in DOMAIN_FILES))
    domain = _load_cached(str(folder), stamp)
    return domain if space is None else domain.goal_space(space)


@lru_cache(maxsize=64)
def _space_cached(domain: Domain, space: str) -> Domain:
    return _with_space(domain, space)


@lru_cache(maxsize=16)
def _load_cached(folder_name: str, stamp: tuple) -> Domain:
    folder = Path(folder_name)
    classes, subclass_class, subclass_types = _read_taxonomy(folder / "taxonomy.txt")
    type_subclass = {t: s for s, ts in subclass_types.items() for t in ts}
    locations, abilities = _read_locations(folder / "locations.txt", type_subclass)
    states = _read_states(folder / "states.txt")
    base = Domain(folder.name, str(folder), classes, subclass_class, subclass_types, locations, abilities, states)
    tpath = folder / "templates.goals"
    try:
        text = tpath.read_text()
    except OSError as e:  # pragma: no cover - checked above
        raise DomainError(f"cannot read: {e.strerror or e}", source=str(tpath)) from None
    return base.with_templates(text, source=str(tpath))
