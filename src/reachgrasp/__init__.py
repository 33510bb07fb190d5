"""reachgrasp: workspace-aware online grasp planning."""

__version__ = "0.1.0"
