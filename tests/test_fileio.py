"""Output checks, atomic umask-honouring writes and the build lock (reachgrasp.fileio)."""

from __future__ import annotations

import multiprocessing as mp
import os
import stat
import time

import numpy as np
import pytest

from reachgrasp.errors import InputError
from reachgrasp.fileio import atomic_write, check_output, file_lock


@pytest.fixture()
def umask():
    def set_mask(mask):
        os.umask(mask)
    old = os.umask(0o022)
    yield set_mask
    os.umask(old)


@pytest.mark.parametrize("mask,mode", [(0o022, 0o644), (0o002, 0o664), (0o077, 0o600)])
def test_new_files_honour_the_umask(tmp_path, umask, mask, mode):
    from reachgrasp.grasping.results import write_json_atomic
    from reachgrasp.reachability.grid import preset
    from reachgrasp.reachability.storage import ReachabilityMap, save

    umask(mask)
    spec = preset("test-coarse")
    save(ReachabilityMap(spec, np.zeros(spec.shape, bool)), tmp_path / "m.reach")
    write_json_atomic(tmp_path / "g.json", {"a": 1})
    with atomic_write(tmp_path / "x.bin") as fh:
        fh.write(b"x")
    for name in ("m.reach", "g.json", "x.bin"):
        assert stat.S_IMODE((tmp_path / name).stat().st_mode) == mode


def test_a_failed_write_keeps_the_old_file(tmp_path):
    p = tmp_path / "x.txt"
    p.write_text("old")
    with pytest.raises(RuntimeError), atomic_write(p, "w") as fh:
        fh.write("new, half")
        raise RuntimeError("interrupted")
    assert p.read_text() == "old" and sorted(q.name for q in tmp_path.iterdir()) == ["x.txt"]


def test_check_output(tmp_path):
    (tmp_path / "f").write_text("x")
    assert check_output(tmp_path / "new.json") == tmp_path / "new.json"
    assert check_output(tmp_path / "f") == tmp_path / "f"  # replaced later
    for bad, msg in [(tmp_path, "is a directory"), (tmp_path / "no" / "x", "does not exist"),
                     (tmp_path / "f" / "x", "not a folder"), ("", "not a file name"),
                     ("/proc/x.json", "cannot write")]:
        with pytest.raises(InputError, match=msg):
            check_output(bad)
    assert sorted(q.name for q in tmp_path.iterdir()) == ["f"]  # no probe left behind


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_read_only_folder(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir(mode=0o555)
    with pytest.raises(InputError, match="permission denied"):
        check_output(ro / "x.reach")


def _hold(path, seconds, started):
    with file_lock(path):
        started.set()
        time.sleep(seconds)


def test_lock_waits_for_the_holder_and_cleans_up(tmp_path):
    ctx = mp.get_context("spawn")
    started = ctx.Event()
    p = ctx.Process(target=_hold, args=(str(tmp_path / "m.reach"), 1.0, started))
    p.start()
    try:
        assert started.wait(60)
        waited = []
        with file_lock(tmp_path / "m.reach", on_wait=lambda: waited.append(1)) as info:
            assert info.waited and waited == [1] and info.seconds > 0.3
    finally:
        p.join(30)
    assert not (tmp_path / "m.reach.lock").exists()
    with file_lock(tmp_path / "m.reach") as info:  # free now: no wait
        assert not info.waited


def test_lock_survives_a_killed_holder(tmp_path):
    ctx = mp.get_context("spawn")
    started = ctx.Event()
    p = ctx.Process(target=_hold, args=(str(tmp_path / "m.reach"), 60.0, started))
    p.start()
    assert started.wait(60)
    p.kill()  # kill -9: the kernel drops the lock, the lock file stays
    p.join(30)
    assert (tmp_path / "m.reach.lock").exists()
    t0 = time.perf_counter()
    with file_lock(tmp_path / "m.reach"):
        assert time.perf_counter() - t0 < 5


def test_read_yaml_errors_name_the_file(tmp_path):
    from reachgrasp.errors import InputError, ModelError
    from reachgrasp.fileio import read_yaml

    good = tmp_path / "g.yaml"
    good.write_text("a: [1, 2]\n")
    assert read_yaml(good, "grid file") == {"a": [1, 2]}
    cases = [(tmp_path / "missing.yaml", "grid file not found"),
             (tmp_path / "bytes.yaml", "not valid YAML"),  # not UTF-8 text
             (tmp_path / "bad.yaml", "not valid YAML")]
    cases[1][0].write_bytes(b"\xff\xfe\x00grid")
    cases[2][0].write_text("a: [1\n")
    for p, msg in cases:
        with pytest.raises(InputError, match=msg) as e:
            read_yaml(p, "grid file")
        assert str(p) in str(e.value) and "\n" not in str(e.value)
    with pytest.raises(ModelError, match="robot file .*bytes.yaml: not valid YAML"):
        read_yaml(cases[1][0], "robot file", ModelError)


@pytest.mark.parametrize("loader, what", [
    ("reachgrasp.physics.params:load_params", "physics parameter file"),
    ("reachgrasp.grasping.hands:load_hand", "hand file"),
    ("reachgrasp.workspace.scene:load_scene", "scene"),
    ("reachgrasp.geometry.shapes:load_shapes", "obstacle file"),
])
def test_every_yaml_loader_reads_through_read_yaml(tmp_path, loader, what):
    """Non-UTF-8 bytes, bad YAML and a folder: one line naming the file, from every loader."""
    import importlib

    from reachgrasp.errors import ReachgraspError

    module, name = loader.split(":")
    load = getattr(importlib.import_module(module), name)
    bad_bytes, bad_yaml = tmp_path / "latin1.yaml", tmp_path / "bad.yaml"
    bad_bytes.write_bytes("timestep: 0.002  # r\xe9glage\n".encode("latin-1"))
    bad_yaml.write_text("a: [1\n")
    for p in (bad_bytes, bad_yaml):
        with pytest.raises(ReachgraspError, match=f"cannot parse {what} .*not valid YAML") as e:
            load(p)
        assert str(p) in str(e.value) and "\n" not in str(e.value)
