"""reachgrasp.grasping layer."""
