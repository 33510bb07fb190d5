"""Scene files: the bundled set and clear errors."""

from __future__ import annotations

import numpy as np
import pytest
from scene_helpers import scene_file

from reachgrasp.errors import InputError
from reachgrasp.workspace.scene import bundled_scenes, load_scene


def test_bundled_scene_set():
    names = bundled_scenes()
    for robot in ("fetch", "staubli_barrett"):
        mine = [n for n in names if n.startswith(robot + "/")]
        assert len(mine) == 37 and f"{robot}/crowded" in mine
        sc = load_scene(mine[0])
        assert len(sc.obstacles) == 2 and sc.robot == robot
    assert len(load_scene("fetch/crowded").obstacles) == 6


def test_scene_errors(tmp_path, coarse_reach):
    with pytest.raises(InputError, match="inside obstacle 'b'"):
        load_scene(str(scene_file(tmp_path, coarse_reach, obstacles=[
            {"type": "box", "name": "b", "size": [0.3, 0.3, 0.3], "xyz": [0.65, 0.1, 0.6]}])))
    with pytest.raises(InputError, match="not a bundled robot"):
        load_scene(str(scene_file(tmp_path, coarse_reach, robot="r2d2")))
    with pytest.raises(InputError, match="neither a file nor a bundled scene"):
        load_scene("fetch/nowhere")
    bad = tmp_path / "bad.yaml"
    bad.write_text("robot: [fetch\n")
    with pytest.raises(InputError, match="cannot parse"):
        load_scene(str(bad))




def test_object_probes_are_computed_once_per_object_and_read_only():
    """The clearance probes are kept on the object: a second call returns the same arrays,
    which cannot be written, and equal those of a fresh copy of the object."""
    import dataclasses

    from reachgrasp.grasping.objects import load_object
    from reachgrasp.workspace.scene import object_probes

    obj = load_object("cylinder:0.03:0.1")
    a = object_probes(obj)
    b = object_probes(obj)
    assert a[0] is b[0] and a[1] is b[1]
    assert not a[0].flags.writeable and not a[1].flags.writeable
    fresh = object_probes(dataclasses.replace(obj))
    assert fresh[0] is not a[0]
    np.testing.assert_array_equal(fresh[0], a[0])
    np.testing.assert_array_equal(fresh[1], a[1])
    assert len(object_probes(obj, 0.01)[1]) < len(a[1])  # a deeper tolerance: fewer nodes
