"""reachgrasp.robots layer."""
