"""A damaged .reach file is refused with a clean FileFormatError or read exactly as written;
it never loads as a different map (flipped bytes, truncation, edited header entries)."""

from __future__ import annotations

import io
import json
import zipfile

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from map_helpers import shell_map

from reachgrasp.errors import FileFormatError
from reachgrasp.reachability.grid import GridSpec
from reachgrasp.reachability.header import DIGEST_KEY
from reachgrasp.reachability.storage import ReachabilityMap, load, save

#: 4 x 4 x 3 x 2 x 4 x 4 = 1,536 cells: a small file (about 3 kB) whose every part is hit.
SPEC = GridSpec(0.1, 0.9, 0.2, -0.4, 0.4, 0.2, 0.1, 0.7, 0.2, -np.pi, np.pi, np.pi,
                -np.pi, np.pi, np.pi / 2, -np.pi, np.pi, np.pi / 2)


@pytest.fixture(scope="module")
def original(tmp_path_factory):
    reach = shell_map(SPEC)
    idx = np.flatnonzero(reach)[::3]
    q = np.random.default_rng(0).uniform(-2, 2, (len(idx), 3)).astype(np.float32)
    m = ReachabilityMap(SPEC, reach, joint_indices=idx, joint_values=q,
                        joint_names=["j0", "j1", "j2"], robot="fetch", model_hash="ab" * 32,
                        fixtures=[{"type": "box", "name": "floor", "size": [1, 1, 0.1],
                                   "xyz": [0, 0, -0.05]}],
                        build={"seed": 3}, timings={"build_seconds": 1.5}).with_sdf()
    path = save(m, tmp_path_factory.mktemp("orig") / "m.reach")
    return path.read_bytes(), load(path)


def _same(a: ReachabilityMap, b: ReachabilityMap) -> bool:
    return (a.spec == b.spec and np.array_equal(a.reachable, b.reachable)
            and np.array_equal(a.sdf, b.sdf) and np.array_equal(a.joint_indices, b.joint_indices)
            and np.array_equal(a.joint_values, b.joint_values) and a.joint_names == b.joint_names
            and a.robot == b.robot and a.model_hash == b.model_hash and a.fixtures == b.fixtures
            and a.build == b.build and a.timings == b.timings and a.sdf_info == b.sdf_info)


def _outcome(path, data: bytes, want: ReachabilityMap | None) -> str:
    """'error' (clean), 'same' (identical map) or 'loaded' (only when ``want`` is None)."""
    path.write_bytes(data)
    try:
        m = load(path)
    except FileFormatError as exc:
        assert "\n" not in str(exc)
        return "error"
    if want is not None:
        assert _same(m, want), "a damaged file loaded as a different map"
        return "same"
    return "loaded"


def _positions(n: int) -> list[int]:
    """Every byte of the first 64 and last 200 (the first local header, the central
    directory and end record) and every 13th byte in between."""
    return sorted(set(range(min(64, n))) | set(range(max(0, n - 200), n))
                  | set(range(0, n, 13)))


def test_flipped_bytes_anywhere(tmp_path, original):
    data, want = original
    seen = {"error": 0, "same": 0}
    for i in _positions(len(data)):
        for mask in (0x01, 0xFF):
            b = bytearray(data)
            b[i] ^= mask
            seen[_outcome(tmp_path / "x.reach", bytes(b), want)] += 1
    assert seen["error"] > 0.5 * sum(seen.values())  # most bytes matter, and are caught


def test_truncated_anywhere(tmp_path, original):
    data, want = original
    for n in sorted(set(range(0, len(data), 13)) | set(range(len(data) - 40, len(data)))):
        assert _outcome(tmp_path / "x.reach", data[:n], want) == "error"


def _members(data: bytes) -> dict[str, bytes]:
    with zipfile.ZipFile(io.BytesIO(data)) as z:
        return {n: z.read(n) for n in z.namelist()}


def _zip(members: dict[str, bytes]) -> bytes:
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as z:
        for n, b in members.items():
            z.writestr(n, b)
    return buf.getvalue()


def _leaves(obj, path=()):
    """Paths of every entry (mappings and lists, nested) of a JSON object."""
    items = obj.items() if isinstance(obj, dict) else enumerate(obj)
    for k, v in items:
        yield path + (k,)
        if isinstance(v, (dict, list)):
            yield from _leaves(v, path + (k,))


def _edited(h: dict, path: tuple, value) -> dict:
    h = json.loads(json.dumps(h))
    node = h
    for k in path[:-1]:
        node = node[k]
    if value is _DELETE:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return h


_DELETE = object()
_VALUES = [_DELETE, None, "x", -1.5, [1, "a"], {"type": "box"}]


def test_every_header_entry_edited(tmp_path, original):
    """With the checksum in place every edit is refused; in an older file without one
    (no checksum to check) an edit is refused or loads, but never raises anything else."""
    data, want = original
    members = _members(data)
    h = json.loads(members["header.json"])
    outcomes = {"error": 0, "loaded": 0}
    for path in _leaves(h):
        if path == (DIGEST_KEY,):
            continue
        for value in _VALUES:
            if isinstance(path[-1], int) and value is _DELETE:
                continue
            e = _edited(h, path, value)
            if e == h:
                continue
            text = json.dumps(e).encode()
            assert _outcome(tmp_path / "x.reach", _zip({**members, "header.json": text}),
                            want) == "error"
            e.pop(DIGEST_KEY)
            outcomes[_outcome(tmp_path / "x.reach",
                              _zip({**members, "header.json": json.dumps(e).encode()}),
                              None)] += 1
    assert outcomes["error"] > 0 and outcomes["loaded"] > 0


def test_members_swapped_or_missing(tmp_path, original):
    data, want = original
    members = _members(data)
    names = [n for n in members if n.endswith(".npy")]
    for n in names:
        damaged = dict(members)
        del damaged[n]
        assert _outcome(tmp_path / "x.reach", _zip(damaged), want) == "error"
        for other in names:
            if other != n:
                assert _outcome(tmp_path / "x.reach",
                                _zip({**members, n: members[other]}), want) == "error"
    assert _outcome(tmp_path / "x.reach", _zip(members), want) == "same"


@settings(max_examples=150, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.tuples(st.integers(0, 10**6), st.integers(1, 255)), min_size=1,
                max_size=8))
def test_random_damage(tmp_path, original, damage):
    data, want = original
    b = bytearray(data)
    for pos, mask in damage:
        b[pos % len(b)] ^= mask
    _outcome(tmp_path / "x.reach", bytes(b), want)
