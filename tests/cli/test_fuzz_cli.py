"""Fuzzing the command line: malformed numbers, files and YAML scenes always end in exit code 2
with exactly one line on stderr and no traceback (``REACHGRASP_FUZZ_EXAMPLES=N`` for more
examples per test)."""

from __future__ import annotations

import copy
import os

import pytest
import yaml
from bad_files import scene_dict
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from map_helpers import shell_map

from reachgrasp.cli import main
from reachgrasp.reachability.grid import preset
from reachgrasp.reachability.storage import ReachabilityMap, save

#: examples per test (60 keeps each test to a few seconds; set more for a longer campaign)
FUZZ = settings(max_examples=int(os.environ.get("REACHGRASP_FUZZ_EXAMPLES", "60")),
                deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture])


@pytest.fixture(scope="module")
def where(tmp_path_factory, coarse_reach):
    d = tmp_path_factory.mktemp("fuzz")
    spec = preset("test-coarse")
    save(ReachabilityMap(spec, shell_map(spec)).with_sdf(), d / "m.reach")
    return d, coarse_reach


def _one_clean_line(capsys, argv) -> str:
    capsys.readouterr()
    rc = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert rc == 2 and len(lines) == 1 and "Traceback" not in err, (argv, rc, out, err)
    assert lines[0].startswith("reachgrasp"), err
    return lines[0]


# ------------------------------------------------------------------------------ numbers
_text = st.text(st.characters(codec="utf-8", exclude_characters="\x00"), min_size=0,
                max_size=12)
not_a_number = _text.filter(lambda s: not _is_float(s))
not_finite = st.sampled_from(["nan", "-nan", "inf", "-inf", "Infinity", "-Infinity", "1e400",
                              "-1e999", "NaN"])
beyond = st.floats(1e6, 1e300, exclude_min=True).flatmap(
    lambda v: st.sampled_from([repr(v), repr(-v)]))
fractions = st.floats(-1e6, 1e6).filter(lambda v: v != int(v)).map(repr)


def _is_float(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


def _int_outside(lo: int, hi: int | None):
    below = st.integers(max_value=lo - 1)
    return (below if hi is None else st.one_of(below, st.integers(min_value=hi + 1))).map(str)


def _bad_int(lo, hi=None):
    return st.one_of(not_a_number, fractions, not_finite, _int_outside(lo, hi))


Q = ["reach", "query", "{m}", "--json", "--xyz", "0.5", "0", "0.5", "--rpy", "0", "0"]
P = ["plan", "--object", "sphere:0.04", "-o", "{d}/g.json"]
B = ["reach", "build", "--grid", "test-coarse", "-o", "{d}/b.reach"]
NUMBER_OPTIONS = [
    (P + ["--steps"], _bad_int(1, 10_000_000)),
    (P + ["--best"], _bad_int(1, 1000)),
    (P + ["--candidates"], _bad_int(1, 10_000)),
    (P + ["--restarts"], _bad_int(0, 100)),
    (P + ["--chains"], _bad_int(1, 256)),
    (P + ["--seed"], _bad_int(0, 2**32 - 1)),
    (B + ["--workers"], _bad_int(1, 1024)),
    (B + ["--ratio"], st.one_of(not_a_number, not_finite,
                                st.floats(-1e300, 0).map(repr))),
    (Q, st.one_of(not_a_number, not_finite, beyond)),                       # last rpy
    (["reach", "plot", "{m}", "-o", "{d}/p.png", "--z"], st.one_of(not_a_number, not_finite,
                                                                   beyond)),
    (["reach", "embed", "{m}", "--obstacles", "{d}/o.yaml", "-o", "{d}/e.reach", "--margin"],
     st.one_of(not_a_number, not_finite, st.floats(-1e300, 0, exclude_max=True).map(repr))),
    (["ik", "--robot", "fetch", "--xyz", "0.7", "0"], st.one_of(not_a_number, not_finite,
                                                                beyond)),
]


@FUZZ
@given(st.data())
def test_malformed_numbers(capsys, where, data):
    d, _ = where
    argv, values = data.draw(st.sampled_from(NUMBER_OPTIONS))
    value = data.draw(values)
    argv = [a.format(d=d, m=d / "m.reach") for a in argv]
    line = _one_clean_line(capsys, argv + [value])
    assert "argument" in line or "expected" in line


# ------------------------------------------------------------------------------ files
FILE_ARGS = {
    "mesh": (lambda f: ["plan", "--object", f, "-o", "{d}/g.json"],
             [".stl", ".obj", ".ply", ".off", ".glb", ".dae", ".xyz"]),
    "map": (lambda f: ["reach", "info", f], [".reach"]),
    "map query": (lambda f: ["reach", "query", f, "--xyz", "0", "0", "0", "--rpy", "0", "0",
                             "0"], [".reach"]),
    "poses": (lambda f: ["reach", "query", "{m}", "--poses", f, "-o", "{d}/o.npz"], [".npy"]),
    "hand": (lambda f: ["plan", "--object", "sphere:0.04", "--hand", f, "-o", "{d}/g.json"],
             [".yaml"]),
    "urdf": (lambda f: ["ik", "--robot", f, "--base", "a", "--tip", "b", "--xyz", "0", "0",
                        "0"], [".urdf"]),
    "scene": (lambda f: ["plan", "--scene", f, "-o", "{d}/g.json"], [".yaml"]),
    "obstacles": (lambda f: ["reach", "embed", "{m}", "--obstacles", f, "-o", "{d}/e.reach"],
                  [".yaml"]),
    "hand spheres": (lambda f: ["reach", "embed", "{m}", "--obstacles", "{d}/o.yaml",
                                "--hand-spheres", f, "-o", "{d}/e.reach"], [".yaml", ".npz"]),
    "grasps": (lambda f: ["rank", f, "--scene", "{d}/ok.yaml", "-o", "{d}/r.json"],
               [".json"]),
}


def _valid_list(kind: str, content: bytes) -> bool:
    """A grasp or obstacle file that happens to be a (possibly empty) valid list."""
    import json

    try:
        v = (json.loads(content) if kind == "grasps" else yaml.safe_load(content)
             if kind == "obstacles" else None)
    except (ValueError, yaml.YAMLError):
        return False
    if isinstance(v, dict):
        v = v.get("grasps", v.get("obstacles", v.get("shapes")))
    return isinstance(v, list) and not v


@FUZZ
@given(st.data())
def test_malformed_files(capsys, where, data):
    d, fetch = where
    (d / "o.yaml").write_text("- {type: box, size: [0.1, 0.1, 0.1], xyz: [0.5, 0, 0.5]}\n")
    (d / "ok.yaml").write_text(yaml.safe_dump(scene_dict(fetch)))
    kind = data.draw(st.sampled_from(sorted(FILE_ARGS)))
    make, suffixes = FILE_ARGS[kind]
    f = d / f"fuzz{data.draw(st.sampled_from(suffixes))}"
    content = data.draw(st.one_of(st.binary(max_size=600),
                                  st.binary(max_size=40).map(lambda b: b * 30),
                                  _text.map(str.encode)))
    assume(not _valid_list(kind, content))
    f.write_bytes(content)
    _one_clean_line(capsys, [a.format(d=d, m=d / "m.reach") for a in make(str(f))])


# ------------------------------------------------------------------------------ YAML scenes
def _paths(obj, path=()):
    items = obj.items() if isinstance(obj, dict) else enumerate(obj)
    for k, v in items:
        yield path + (k,), v
        if isinstance(v, (dict, list)):
            yield from _paths(v, path + (k,))


_junk = st.one_of(_text.filter(lambda s: not _is_float(s)), st.none(),
                  st.lists(st.integers(), max_size=2), st.dictionaries(_text, st.integers(),
                                                                       max_size=2))
_NUMERIC_LISTS = ("xyz", "rpy", "size")


def _bad_value(path, value):
    """Values that make the entry at ``path`` malformed (by the scene format)."""
    key = path[-1]
    if key in ("size", "radius", "length") or (len(path) > 1 and path[-2] == "size"):
        return st.one_of(_junk.filter(lambda v: v is not None), not_finite.map(float),
                         st.floats(-10, 0).filter(lambda v: v <= 0))
    if key in _NUMERIC_LISTS:
        return st.one_of(_junk, st.lists(st.floats(-1, 1), min_size=0, max_size=2),
                         st.just([float("nan"), 0.0, 0.0]))
    if len(path) > 1 and path[-2] in ("xyz", "rpy"):
        return st.one_of(_junk.filter(lambda v: v is not None), not_finite.map(float))
    if key == "type":
        return st.one_of(_text.filter(lambda s: s.lower() not in
                                      ("box", "sphere", "cylinder", "capsule", "mesh")),
                         st.integers())
    if key == "spec":
        return st.one_of(st.integers(), st.sampled_from(["cylinder:-1:2", "box:1:2", "zzz",
                                                         "sphere:nan", "ycb:", "sphere:50"]))
    if key in ("robot", "reachability"):
        return st.one_of(st.integers(), st.lists(st.integers(), max_size=2),
                         st.sampled_from(["nope", "fetch-nope", "x.reach"]))
    if key == "name":
        return st.one_of(st.lists(st.integers(), min_size=1, max_size=2),
                         st.dictionaries(_text, st.integers(), min_size=1, max_size=2))
    if key in ("object", "table"):
        return st.one_of(_text, st.integers(), st.lists(st.integers(), min_size=1))
    if key == "obstacles":
        return st.one_of(_text.filter(bool), st.integers(), st.lists(_text, min_size=1))
    return st.nothing()


@FUZZ
@given(st.data())
def test_malformed_scene_yaml(capsys, where, data):
    d, fetch = where
    scene = scene_dict(fetch)
    choices = [(p, v) for p, v in _paths(scene) if not _bad_value(p, v).is_empty]
    path, value = data.draw(st.sampled_from(choices))
    mode = data.draw(st.sampled_from(["replace", "delete", "syntax"]))
    s = copy.deepcopy(scene)
    node = s
    for k in path[:-1]:
        node = node[k]
    # required keys (a scene without 'reachability' takes its robot's default grid)
    if mode == "delete" and path[-1] in ("object", "robot", "spec", "type", "size", "radius"):
        del node[path[-1]]
        text = yaml.safe_dump(s)
    elif mode == "syntax":
        full = yaml.safe_dump(s)
        text = full[: data.draw(st.integers(0, len(full)))] + "\n- [unclosed: {"
    else:
        node[path[-1]] = data.draw(_bad_value(path, value))
        text = yaml.safe_dump(s)
    f = d / "scene.yaml"
    f.write_text(text)
    _one_clean_line(capsys, ["plan", "--scene", str(f), "--steps", "50", "-o",
                             str(d / "g.json")])
