"""``python -m racketopt``."""

from .launch import run

run()
