"""reachgrasp.reachability layer."""
