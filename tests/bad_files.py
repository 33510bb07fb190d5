"""Malformed input files for the CLI hardening tests: meshes, URDFs, hands, scenes, maps."""

from __future__ import annotations

import copy
import hashlib
import io
import json
import zipfile
from pathlib import Path

import numpy as np
import yaml

from reachgrasp.grasping.hands import HANDS_DIR


def meshes(d: Path) -> None:
    import trimesh

    rng = np.random.default_rng(0)
    (d / "rand.stl").write_bytes(rng.bytes(4000))
    (d / "zero.stl").write_bytes(bytes(4000))
    (d / "rand.obj").write_bytes(rng.bytes(3000))
    (d / "empty.stl").write_bytes(b"")
    trimesh.creation.box(extents=[200, 200, 200]).export(d / "mm_cube.stl")  # millimetres
    trimesh.creation.box(extents=[0.05, 0.05, 0.0]).export(d / "flat.stl")   # zero volume
    trimesh.creation.box(extents=[0.05, 0.05, 0.05]).export(d / "cube.stl")


def _urdf(joints: str, links=("a", "b", "c"), col: str = "") -> str:
    body = "".join(f'<link name="{n}">{col if n == "b" else ""}</link>' for n in links)
    return f'<robot name="r">{body}{joints}</robot>'


def _joint(name, parent, child, axis="0 0 1", kind="revolute",
           limit='<limit lower="-1" upper="1"/>', extra=""):
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{child}"/><axis xyz="{axis}"/>{limit}{extra}</joint>')


def _col(geometry: str) -> str:
    return f"<collision><geometry>{geometry}</geometry></collision>"


URDFS = {
    "ok": _urdf(_joint("j1", "a", "b") + _joint("j2", "b", "c")),
    "axis0": _urdf(_joint("j1", "a", "b", "0 0 0") + _joint("j2", "b", "c")),
    "axisnan": _urdf(_joint("j1", "a", "b", "nan 0 1") + _joint("j2", "b", "c")),
    "cycle": _urdf(_joint("j1", "a", "b") + _joint("j2", "b", "c") + _joint("j3", "c", "a")),
    "cycle_loop": _urdf(_joint("j1", "b", "c") + _joint("j2", "c", "b")),
    "two_parents": _urdf(_joint("j1", "a", "c") + _joint("j2", "b", "c")),
    "dup_joint": _urdf(_joint("j1", "a", "b") + _joint("j1", "b", "c")),
    "dup_link": _urdf(_joint("j1", "a", "b") + _joint("j2", "b", "c"), ("a", "b", "c", "c")),
    "ball": _urdf(_joint("j1", "a", "b", kind="ball") + _joint("j2", "b", "c")),
    "floating": _urdf(_joint("j1", "a", "b", kind="floating") + _joint("j2", "b", "c")),
    "origin_nan": _urdf(_joint("j1", "a", "b", extra='<origin xyz="nan 0 0"/>')
                        + _joint("j2", "b", "c")),
    "mimic_self": _urdf(_joint("j1", "a", "b", extra='<mimic joint="j1"/>')
                        + _joint("j2", "b", "c")),
    "mimic_unknown": _urdf(_joint("j1", "a", "b") + _joint("j2", "b", "c",
                                                           extra='<mimic joint="zz"/>')),
}
_OK = _joint("j1", "a", "b") + _joint("j2", "b", "c")
URDFS.update({
    "box_neg": _urdf(_OK, col=_col('<box size="-0.1 0.1 0.1"/>')),
    "box_two": _urdf(_OK, col=_col('<box size="0.1 0.1"/>')),
    "sphere_nan": _urdf(_OK, col=_col('<sphere radius="nan"/>')),
    "cyl_neg": _urdf(_OK, col=_col('<cylinder radius="-0.1" length="0.2"/>')),
    "cyl_zero": _urdf(_OK, col=_col('<cylinder radius="0.1" length="0"/>')),
    "mesh_rand": _urdf(_OK, col=_col('<mesh filename="rand.stl"/>')),
    "mesh_zero": _urdf(_OK, col=_col('<mesh filename="zero.stl"/>')),
    "mesh_mm": _urdf(_OK, col=_col('<mesh filename="mm_cube.stl"/>')),
    "mesh_scale_nan": _urdf(_OK, col=_col('<mesh filename="cube.stl" scale="1 nan 1"/>')),
})


def urdfs(d: Path) -> None:
    for name, text in URDFS.items():
        (d / f"{name}.urdf").write_text(text)


def _hand_base() -> dict:
    return yaml.safe_load((HANDS_DIR / "fetch_gripper.yaml").read_text())


HAND_EDITS = {
    "spacing_tiny": lambda h: h.update(sample_spacing=1e-7),
    "link_spacing_tiny": lambda h: h["links"][0].update(sample_spacing=1e-7),
    "link_huge": lambda h: h["links"][1].update(collision=[{"type": "box",
                                                            "size": [100, 100, 100]}]),
    "ratio_nan": lambda h: h["joints"][0].update(ratio=float("nan")),
    "closing_nan": lambda h: h["dofs"][0].update(closing=float("nan")),
    "default_out": lambda h: h["dofs"][0].update(default=5.0),
    "limits_reversed": lambda h: h["joints"][0].update(limits=[1, 0]),
    "name_list": lambda h: h.update(name=[1]),
    "eg_ragged": lambda h: h["eigengrasps"].update(vectors=[[1], [1, 2]]),
}


def hands(d: Path) -> None:
    for name, edit in HAND_EDITS.items():
        h = copy.deepcopy(_hand_base())
        edit(h)
        (d / f"hand_{name}.yaml").write_text(yaml.safe_dump(h))
    mm = copy.deepcopy(_hand_base())
    mm["links"][1]["collision"] = [{"type": "mesh", "path": str(d / "mm_cube.stl")}]
    (d / "hand_mesh_mm.yaml").write_text(yaml.safe_dump(mm))


def scene_dict(reach: str | Path) -> dict:
    """A Fetch scene on map ``reach`` (as tests/scene_helpers.scene_file)."""
    return {"name": "test/bad", "robot": "fetch", "reachability": str(reach),
            "object": {"spec": "cylinder:0.0375:0.25", "xyz": [0.65, 0.1, 0.6]},
            "table": {"type": "box", "size": [0.5, 0.8, 0.6], "xyz": [0.8, 0.1, 0.3]},
            "obstacles": [{"type": "box", "name": "b", "size": [0.06, 0.06, 0.2],
                           "xyz": [0.62, 0.3, 0.7]}]}


def write_scene(path: Path, d: dict) -> Path:
    path.write_text(yaml.safe_dump(d))
    return path


# ---------------------------------------------------------------------------- .reach files
def rewrite(src: Path, dst: Path, edit_header=None, edit_arrays=None,
            fix_digest: bool = False) -> Path:
    """Copy a .reach file with its header and/or arrays edited. Array edits update the
    members' checksums; ``fix_digest`` also recomputes the header checksum (a deliberate,
    consistent edit), otherwise the header keeps its old one."""
    from reachgrasp.reachability.header import DIGEST_KEY, header_digest

    with zipfile.ZipFile(src) as z:
        members = {n: z.read(n) for n in z.namelist()}
    h = json.loads(members["header.json"])
    if edit_arrays is not None:
        arrays = {n[:-4]: np.lib.format.read_array(io.BytesIO(b))
                  for n, b in members.items() if n.endswith(".npy")}
        edit_arrays(arrays)
        for name, a in arrays.items():
            buf = io.BytesIO()
            np.lib.format.write_array(buf, a)
            members[f"{name}.npy"] = buf.getvalue()
            h["arrays"][name]["sha256"] = hashlib.sha256(buf.getvalue()).hexdigest()
    if edit_header is not None:
        edit_header(h)
    if fix_digest:
        h[DIGEST_KEY] = header_digest(h)
    members["header.json"] = json.dumps(h).encode()
    with zipfile.ZipFile(dst, "w") as z:
        for n, b in members.items():
            z.writestr(n, b)
    return dst


def _set(key, value):
    def edit(h):
        h[key] = value
    return edit


#: Header edits made as if by hand in an older file (no checksum to catch them): each must
#: still be refused by the type checks.
HEADER_EDITS = {
    "joint_names_number": _set("joint_names", 5),
    "timings_list": _set("timings", [1, 2]),
    "sdf_info_string": _set("sdf_info", "x"),
    "build_string": _set("build", "x"),
    "build_list": _set("build", [1]),
    "build_embedded_number": _set("build", {"embedded_obstacles": 5}),
    "fixtures_string": _set("fixtures", "abc"),
    "fixtures_mapping": _set("fixtures", {"a": 1}),
    "fixtures_bad_shape": _set("fixtures", [{"type": "box", "size": "abc"}]),
    "robot_list": _set("robot", [1]),
    "sdf_ratio_string": lambda h: h["sdf_info"].update(ratio="abc"),
    "timing_string": lambda h: h["timings"].update(build_seconds="abc"),
    "spec_step_string": lambda h: h["spec"].update(x_step="abc"),
}


def _nan_sdf(a):
    a["sdf"][(0,) * 6] = np.nan


def _nan_joints(a):
    a["joint_values"][:] = np.nan


def _flip_sign(a):
    i = np.flatnonzero(a["reachable"].ravel())[0]
    a["sdf"].reshape(-1)[i] = -1.0


def _unreachable_solution(a):
    r = a["reachable"].reshape(-1)
    i = int(a["joint_indices"][0])
    r[i] = False
    a["sdf"].reshape(-1)[i] = -0.5


ARRAY_EDITS = {"nan_sdf": _nan_sdf, "nan_joints": _nan_joints, "sdf_sign": _flip_sign,
               "unreachable_solution": _unreachable_solution}


def maps(d: Path, src: Path) -> None:
    """Damaged copies of the map ``src`` in ``d``: ``h_<edit>.reach`` (header edits,
    checksum removed as in an older file), ``a_<edit>.reach`` (consistent array edits),
    ``edited.reach`` (a header edit that keeps the old checksum), and raw damage."""
    from reachgrasp.reachability.header import DIGEST_KEY

    for name, edit in HEADER_EDITS.items():
        def drop_digest(h, edit=edit):
            edit(h)
            h.pop(DIGEST_KEY, None)
        rewrite(src, d / f"h_{name}.reach", edit_header=drop_digest)
    for name, edit in ARRAY_EDITS.items():
        rewrite(src, d / f"a_{name}.reach", edit_arrays=edit, fix_digest=True)
    rewrite(src, d / "edited.reach", edit_header=lambda h: h["spec"].update(
        x_min=h["spec"]["x_min"] + 0.05, x_max=h["spec"]["x_max"] + 0.05))
    data = src.read_bytes()
    (d / "truncated.reach").write_bytes(data[: len(data) // 2])
    (d / "randbytes.reach").write_bytes(np.random.default_rng(2).bytes(5000))
