"""reachgrasp.evaluation layer."""
