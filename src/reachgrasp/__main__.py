"""``python -m reachgrasp`` entry point."""

from reachgrasp.cli import entry

entry()
