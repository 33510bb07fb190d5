import json
import zipfile

import numpy as np
import pytest

from reachgrasp.errors import FileFormatError, InputError
from reachgrasp.reachability.storage import FORMAT_NAME, ReachabilityMap, load, read_header, save


@pytest.fixture()
def rmap(spec, shell):
    idx = np.flatnonzero(shell)[::7]
    rng = np.random.default_rng(1)
    return ReachabilityMap(
        spec=spec, reachable=shell, joint_indices=idx[::-1],  # unsorted on purpose
        joint_values=rng.normal(size=(len(idx), 7)).astype(np.float32),
        joint_names=[f"j{i}" for i in range(7)], robot="fetch", model_hash="ab" * 32,
        fixtures=[{"type": "box", "size": [1, 1, 0.1], "xyz": [0, 0, 0], "rpy": [0, 0, 0]}],
        build={"seed": 3, "ik_tol": 1e-4, "workers": 2}, timings={"build_seconds": 12.5},
    ).with_sdf()


def test_roundtrip_keeps_everything(rmap, tmp_path):
    p = save(rmap, tmp_path / "m.reach")
    m = load(p, expect_model_hash="ab" * 32, expect_robot="fetch")
    assert m.spec == rmap.spec
    assert np.array_equal(m.reachable, rmap.reachable)
    assert np.array_equal(m.sdf, rmap.sdf) and m.sdf.dtype == np.float32
    assert np.array_equal(m.joint_indices, rmap.joint_indices)
    assert np.array_equal(m.joint_values, rmap.joint_values)
    assert (m.joint_names, m.robot, m.model_hash) == (rmap.joint_names, "fetch", "ab" * 32)
    assert m.fixtures == rmap.fixtures and m.build == rmap.build
    assert m.sdf_info["method"] == "edt" and m.timings["build_seconds"] == 12.5
    assert read_header(p)["format"] == FORMAT_NAME
    # no temporary files left behind, overwriting works
    save(m, p)
    assert [f.name for f in tmp_path.iterdir()] == ["m.reach"]


def test_joint_solution_lookup(rmap):
    assert np.all(np.diff(rmap.joint_indices) > 0)  # sorted on construction
    i = int(rmap.joint_indices[3])
    assert np.array_equal(rmap.joint_solution(i), rmap.joint_values[3])
    unreachable = int(np.flatnonzero(~rmap.reachable.ravel())[0])
    assert rmap.joint_solution(unreachable) is None


def test_with_sdf_returns_new_map(spec, shell):
    m = ReachabilityMap(spec, shell)
    m2 = m.with_sdf(ratio=2.0)
    assert m.sdf is None and m2.sdf is not None and m2.sdf_info["ratio"] == 2.0
    with pytest.raises(InputError, match="no SDF"):
        m.field()
    f = m2.field()
    assert f.value(spec.poses_of([int(np.flatnonzero(shell)[0])]))[0] > 0


def test_constructor_validates(spec, shell):
    with pytest.raises(InputError):
        ReachabilityMap(spec, shell[:2])
    with pytest.raises(InputError):
        ReachabilityMap(spec, shell, joint_indices=[1, 2], joint_values=np.zeros((3, 7)))
    with pytest.raises(InputError):
        ReachabilityMap(spec, shell, joint_indices=[spec.n_cells], joint_values=np.zeros((1, 2)))


def test_missing_file(tmp_path):
    with pytest.raises(FileFormatError, match="not found"):
        load(tmp_path / "nope.reach")


def test_truncated_file(rmap, tmp_path):
    p = save(rmap, tmp_path / "m.reach")
    data = p.read_bytes()
    p.write_bytes(data[: len(data) // 2])
    with pytest.raises(FileFormatError, match="truncated|corrupt"):
        load(p)


def test_garbage_and_other_formats(tmp_path):
    p = tmp_path / "x.reach"
    p.write_bytes(b"hello, not a zip at all" * 10)
    with pytest.raises(FileFormatError, match="not a reachgrasp"):
        load(p)
    np.savez(tmp_path / "plain.npz", a=np.zeros(3))
    with pytest.raises(FileFormatError, match="not a reachgrasp"):
        load(tmp_path / "plain.npz")
    with zipfile.ZipFile(p, "w") as zf:
        zf.writestr("header.json", json.dumps({"format": "other-thing", "format_version": 1}))
    with pytest.raises(FileFormatError, match="another format"):
        load(p)


def _rewrite(path, header_edit=None, member_edit=None):
    with zipfile.ZipFile(path) as zf:
        items = {n: zf.read(n) for n in zf.namelist()}
    h = json.loads(items["header.json"])
    if header_edit:
        header_edit(h)
    items["header.json"] = json.dumps(h).encode()
    if member_edit:
        member_edit(items)
    with zipfile.ZipFile(path, "w") as zf:
        for n, b in items.items():
            zf.writestr(n, b)


def test_wrong_version(rmap, tmp_path):
    p = save(rmap, tmp_path / "m.reach")
    _rewrite(p, header_edit=lambda h: h.update(format_version=99))
    with pytest.raises(FileFormatError, match="format_version 99"):
        load(p)


def test_checksum_mismatch(rmap, tmp_path):
    p = save(rmap, tmp_path / "m.reach")

    def flip(items):
        b = bytearray(items["sdf.npy"])
        b[-1] ^= 0xFF
        items["sdf.npy"] = bytes(b)

    _rewrite(p, member_edit=flip)
    with pytest.raises(FileFormatError, match="checksum mismatch in member sdf.npy"):
        load(p)


def test_model_and_robot_mismatch(rmap, tmp_path):
    p = save(rmap, tmp_path / "m.reach")
    with pytest.raises(FileFormatError, match="another robot model"):
        load(p, expect_model_hash="cd" * 32)
    with pytest.raises(FileFormatError, match="robot 'fetch'"):
        load(p, expect_robot="staubli")


def test_error_messages_are_one_line(rmap, tmp_path):
    p = save(rmap, tmp_path / "m.reach")
    p.write_bytes(p.read_bytes()[:100])
    with pytest.raises(FileFormatError) as e:
        load(p)
    assert "\n" not in str(e.value)


def test_alternatives_roundtrip_and_format_1_files_still_load(rmap, tmp_path):
    import dataclasses

    rng = np.random.default_rng(2)
    alt = rng.normal(size=(len(rmap.joint_indices), 3, 7)).astype(np.float32)
    alt[::3, 1] = np.nan
    m = dataclasses.replace(rmap, joint_alternatives=alt)
    p = save(m, tmp_path / "m.reach")
    assert read_header(p)["format_version"] == 2
    back = load(p)
    np.testing.assert_array_equal(back.joint_alternatives, alt)

    def to_v1(h):  # as written before format 2 (and before header checksums)
        h["format_version"] = 1
        h.pop("header_sha256", None)
        del h["arrays"]["joint_alternatives"]

    _rewrite(p, to_v1, lambda items: items.pop("joint_alternatives.npy"))
    old = load(p)
    assert old.joint_alternatives.shape == (len(rmap.joint_indices), 0, 7)
    np.testing.assert_array_equal(old.joint_values, rmap.joint_values)
    _rewrite(p, lambda h: h.update(format_version=3))
    with pytest.raises(FileFormatError, match="unsupported format_version 3 .*reads 1, 2"):
        load(p)
    with pytest.raises(InputError, match="joint_alternatives must be"):
        ReachabilityMap(rmap.spec, rmap.reachable, joint_indices=rmap.joint_indices,
                        joint_values=rmap.joint_values, joint_alternatives=alt[:, :, :3])
