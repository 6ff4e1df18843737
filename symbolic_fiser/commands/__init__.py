"""CLI sub-commands. Each module here defines ``register(subparsers)``; cli.py discovers them all."""
