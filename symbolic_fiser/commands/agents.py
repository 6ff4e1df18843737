"""`symbolic-fiser agents`: list the registered agents (privileged ones marked)."""
from __future__ import annotations


def register(subparsers) -> None:
    p = subparsers.add_parser("agents", help="list the registered agents")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..agents import registry
    for line in registry.listing():
        print(line)
    return 0
