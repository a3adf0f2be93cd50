"""The `realgap` command: measure, compare, diagnose, identify, report, history (each with --json
where it prints results), spec, tasks, effects, demo."""

from realgap.cli import loop  # noqa: F401, I001  (registers its commands on `app`, listed first)
from realgap.cli import catalogue  # noqa: F401
from realgap.cli import design  # noqa: F401  (realgap design: the motion to record next)
from realgap.cli.common import app

__all__ = ["app"]
