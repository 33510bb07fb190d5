"""Helpers shared by tests that need a small scene file."""

from __future__ import annotations

import yaml


def scene_file(tmp_path, reach, **over):
    """A Fetch scene file (cylinder on a table, one box obstacle) using map ``reach``."""
    d = {"name": "test/one", "robot": "fetch", "reachability": str(reach),
         "object": {"spec": "cylinder:0.0375:0.25", "xyz": [0.65, 0.1, 0.6]},
         "table": {"type": "box", "size": [0.5, 0.8, 0.6], "xyz": [0.8, 0.1, 0.3]},
         "obstacles": [{"type": "box", "name": "b", "size": [0.06, 0.06, 0.2],
                        "xyz": [0.62, 0.3, 0.7]}]}
    d.update(over)
    p = tmp_path / "scene.yaml"
    p.write_text(yaml.safe_dump(d))
    return p
