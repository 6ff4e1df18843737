"""The goal language: templates, the HandMeThat domain, grounding, and the benchmark's goal strings.

    from symbolic_fiser.logic import load_domain, ground_all, read_benchmark_goal
    domain = load_domain()                       # the packaged HandMeThat domain
    goals = ground_all(domain, observation.world)
    truth = read_benchmark_goal(episode.truth.goal)
"""
from .benchmark import read_benchmark_formula, read_benchmark_goal, read_benchmark_subgoal
from .domain import Domain, DomainError, default_domain_path, load_domain
from .errors import GoalSyntaxError
from .formula import Template
from .grounding import GroundedGoal, goal_key, ground, ground_all, ground_all_lazy, subgoal_key
from .parser import parse_formula, parse_templates
from .semantics import evaluate
from .printer import format_formula, format_subgoal, format_template, format_templates
from .subgoal import Subgoal

__all__ = ["load_domain", "Domain", "DomainError", "default_domain_path", "GoalSyntaxError", "Template",
           "ground", "ground_all", "ground_all_lazy", "GroundedGoal", "goal_key", "subgoal_key", "read_benchmark_goal",
           "read_benchmark_subgoal", "read_benchmark_formula", "parse_templates", "parse_formula",
           "format_formula", "format_subgoal", "format_template", "format_templates", "Subgoal", "evaluate"]
