"""Every bad input of issue 15 (and more of our own) ends in one line on stderr and exit code
2: no traceback, no silent success. Each case names the message it must give.

``{d}`` is a folder of malformed files (:mod:`bad_files`), ``{m}`` a good synthetic map there,
``{fetch}`` a real Fetch map on the test-coarse grid.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from bad_files import hands as write_hands
from bad_files import maps, meshes, scene_dict, urdfs, write_scene
from map_helpers import shell_map

from reachgrasp.cli import main
from reachgrasp.reachability.grid import preset
from reachgrasp.reachability.storage import ReachabilityMap, save

PLAN = ["plan", "--steps", "50", "--best", "2", "--candidates", "4", "--restarts", "0"]
SCENE = PLAN + ["--select", "energy", "--scene"]
IK = ["ik", "--base", "a", "--tip", "c", "--xyz", "0", "0", "0", "--robot"]
Q = ["reach", "query", "{m}", "--xyz", "0.5", "0", "0.5", "--rpy", "0", "0", "0"]
QP = ["reach", "query", "{m}", "-o", "{d}/out.npz", "--poses"]
EMBED = ["reach", "embed", "{m}", "--obstacles", "{d}/obstacles.yaml", "-o", "{d}/e.reach"]
BUILD = ["reach", "build", "--grid", "test-coarse", "--no-progress", "-o"]

#: (id, argv, fragment of the one-line message). "issue:" ids are the holes listed in
#: issue 15; the others are our own.
CASES = [
    # meshes
    ("issue:object mesh of random bytes", PLAN + ["--object", "{d}/rand.stl"], "no usable"),
    ("issue:object mesh of zero bytes", PLAN + ["--object", "{d}/zero.stl"], "no usable"),
    ("issue:URDF mesh of random bytes", IK + ["{d}/mesh_rand.urdf"], "no usable triangles"),
    ("issue:URDF mesh of zero bytes", IK + ["{d}/mesh_zero.urdf"], "no usable triangles"),
    ("issue:mesh in millimetres", PLAN + ["--object", "{d}/mm_cube.stl"], "millimetres"),
    ("issue:sphere:50", PLAN + ["--object", "sphere:50"], "give metres: sphere:0.05"),
    ("issue:zero-volume mesh", PLAN + ["--object", "{d}/flat.stl"], "thinner than 1 mm"),
    ("object mesh random .obj", PLAN + ["--object", "{d}/rand.obj"], "mesh"),
    ("object mesh empty file", PLAN + ["--object", "{d}/empty.stl"], "no usable"),
    ("object box of 1e-9 m", PLAN + ["--object", "box:1e-9:1e-9:1e-9"], "thinner than 1 mm"),
    ("object cylinder in mm", PLAN + ["--object", "cylinder:37.5:250"], "millimetres"),
    ("object spec text", PLAN + ["--object", "cylinder:x:1"], "not a number"),
    ("scene mesh obstacle in mm", SCENE + ["{d}/scene_obstacle_mm.yaml"], "millimetres"),
    ("scene mesh obstacle of random bytes", SCENE + ["{d}/scene_obstacle_rand.yaml"],
     "no usable"),
    ("scene flat mesh obstacle", SCENE + ["{d}/scene_obstacle_flat.yaml"], "encloses no volume"),
    ("embed flat mesh obstacle", EMBED[:4] + ["{d}/obstacles_flat.yaml"] + EMBED[5:],
     "encloses no volume"),
    ("hand link mesh in mm", PLAN + ["--object", "sphere:0.04", "--hand",
                                     "{d}/hand_mesh_mm.yaml"], "limit 1 m"),
    # URDF
    ("issue:joint axis 0 0 0", IK + ["{d}/axis0.urdf"], "non-zero finite axis"),
    ("issue:joints form a cycle", IK + ["{d}/cycle.urdf"], "cycle"),
    ("issue:negative URDF collision size", IK + ["{d}/box_neg.urdf"], "must be positive"),
    ("issue:NaN URDF collision size", IK + ["{d}/sphere_nan.urdf"], "must be positive"),
    ("URDF joint axis NaN", IK + ["{d}/axisnan.urdf"], "non-zero finite axis"),
    ("URDF two-link loop (hung)", IK + ["{d}/cycle_loop.urdf"], "cycle"),
    ("URDF link with two parents", IK + ["{d}/two_parents.urdf"], "two parent joints"),
    ("URDF duplicate joint names", IK + ["{d}/dup_joint.urdf"], "two joints named"),
    ("URDF duplicate link names", IK + ["{d}/dup_link.urdf"], "two links named"),
    ("URDF unknown joint type", IK + ["{d}/ball.urdf"], "unknown type 'ball'"),
    ("URDF floating joint in the chain", IK + ["{d}/floating.urdf"], "floating"),
    ("URDF origin NaN", IK + ["{d}/origin_nan.urdf"], "non-finite origin"),
    ("URDF joint mimics itself", IK + ["{d}/mimic_self.urdf"], "not an independent joint"),
    ("URDF mimic of unknown joint", IK + ["{d}/mimic_unknown.urdf"], "mimics unknown joint"),
    ("URDF box with two sizes", IK + ["{d}/box_two.urdf"], "needs 3 numbers"),
    ("URDF negative cylinder", IK + ["{d}/cyl_neg.urdf"], "must be positive"),
    ("URDF zero-length cylinder", IK + ["{d}/cyl_zero.urdf"], "must be positive"),
    ("URDF link mesh in mm", IK + ["{d}/mesh_mm.urdf"], 'scale="0.001'),
    ("URDF mesh scale NaN", IK + ["{d}/mesh_scale_nan.urdf"], "scale"),
    # reach query
    ("issue:--poses of strings", QP + ["{d}/poses_str.npy"], "real numbers"),
    ("issue:--poses .npz", QP + ["{d}/poses.npz"], ".npz archive"),
    ("issue:--poses complex", QP + ["{d}/poses_complex.npy"], "real numbers"),
    ("issue:query --rpy 1e300", Q[:-3] + ["1e300", "0", "0"], "beyond +-1e6"),
    ("issue:query --xyz -1e19", Q[:3] + ["--xyz", "-1e19", "0", "0.5", "--rpy", "0", "0",
                                          "0"], "beyond +-1e6"),
    ("query --xyz 1e300", Q[:3] + ["--xyz", "1e300", "0", "0.5", "--rpy", "0", "0", "0"],
     "beyond +-1e6"),
    ("query --rpy nan", Q[:-3] + ["nan", "0", "0"], "finite number"),
    ("query --xyz -inf", Q[:3] + ["--xyz", "-inf", "0", "0.5", "--rpy", "0", "0", "0"],
     "finite number"),
    ("query --poses 1e300", QP + ["{d}/poses_big.npy"], "beyond +-1e6"),
    ("query --poses (6,)", QP + ["{d}/poses_1d.npy"], "(N, 6)"),
    ("query --poses random bytes", QP + ["{d}/rand.stl"], "cannot read"),
    ("query --poses missing", QP + ["{d}/nope.npy"], "not found"),
    ("query -o without --poses", Q + ["-o", "{d}/x.npz"], "batch queries"),
    ("query -o into a missing folder", QP[:3] + ["-o", "{d}/nodir/x.npz", "--poses",
                                                  "{d}/poses_int.npy"], "does not exist"),
    # .reach files
    ("issue:header joint_names a number", ["reach", "info", "{d}/h_joint_names_number.reach"],
     "joint_names"),
    ("issue:header timings a list", ["reach", "info", "{d}/h_timings_list.reach"], "timings"),
    ("issue:header sdf_info a string", ["reach", "info", "{d}/h_sdf_info_string.reach"],
     "sdf_info"),
    ("issue:header build a string", ["reach", "info", "{d}/h_build_string.reach"], "build"),
    ("issue:NaN SDF in info", ["reach", "info", "{d}/a_nan_sdf.reach"], "NaN"),
    ("issue:NaN SDF in query", Q[:2] + ["{d}/a_nan_sdf.reach"] + Q[3:], "NaN"),
    ("issue:NaN joint values in info", ["reach", "info", "{d}/a_nan_joints.reach"], "NaN"),
    ("issue:NaN joint values in query", Q[:2] + ["{d}/a_nan_joints.reach"] + Q[3:], "NaN"),
    ("issue:fixtures of the wrong type", ["reach", "info", "{d}/h_fixtures_string.reach"],
     "fixtures"),
    ("header build a list", ["reach", "query", "{d}/h_build_list.reach"] + Q[3:], "build"),
    ("header embedded_obstacles a number", ["reach", "info",
                                            "{d}/h_build_embedded_number.reach"],
     "embedded_obstacles"),
    ("header fixtures a mapping", ["reach", "info", "{d}/h_fixtures_mapping.reach"],
     "fixtures"),
    ("header fixture with bad size", ["reach", "info", "{d}/h_fixtures_bad_shape.reach"],
     "fixture 0"),
    ("header robot a list", ["reach", "info", "{d}/h_robot_list.reach"], "robot"),
    ("header sdf ratio a string", ["reach", "info", "{d}/h_sdf_ratio_string.reach"],
     "sdf_info.ratio"),
    ("header timing a string", ["reach", "info", "{d}/h_timing_string.reach"], "timing"),
    ("header grid step a string", ["reach", "info", "{d}/h_spec_step_string.reach"],
     "x_step"),
    ("header edited (checksum kept)", ["reach", "info", "{d}/edited.reach"],
     "header checksum"),
    ("SDF sign against reachable", ["reach", "info", "{d}/a_sdf_sign.reach"], "sign"),
    ("joint solution of an unreachable cell", ["reach", "info",
                                               "{d}/a_unreachable_solution.reach"],
     "unreachable cells"),
    ("truncated map", ["reach", "info", "{d}/truncated.reach"], "truncated"),
    ("map of random bytes", ["reach", "info", "{d}/randbytes.reach"], "not a reachgrasp"),
    ("map is a folder", ["reach", "info", "{d}"], "not a file"),
    ("scene with NaN-SDF map", SCENE + ["{d}/scene_nan_map.yaml"], "NaN"),
    ("scene with bad-build map", SCENE + ["{d}/scene_build_list_map.yaml"], "build"),
    # scenes
    ("issue:scene xyz: abc", SCENE + ["{d}/scene_xyz_abc.yaml"], "must be numbers"),
    ("issue:scene xyz: {x: 1}", SCENE + ["{d}/scene_xyz_map.yaml"], "must be numbers"),
    ("issue:mesh obstacle scale: abc", SCENE + ["{d}/scene_scale_abc.yaml"], "scale"),
    ("issue:obstacle size: abc", SCENE + ["{d}/scene_size_abc.yaml"], "size must be numbers"),
    ("issue:obstacle overlaps the object", SCENE + ["{d}/scene_overlap.yaml"],
     "overlaps obstacle 'ov'"),
    ("small obstacle inside the object", SCENE + ["{d}/scene_inside.yaml"],
     "overlaps obstacle 'in'"),
    ("object sunk into the table", SCENE + ["{d}/scene_sunk.yaml"], "overlaps the table"),
    ("object far outside the workspace", SCENE + ["{d}/scene_far.yaml"], "workspace"),
    ("scene radius: abc", SCENE + ["{d}/scene_radius_abc.yaml"], "radius must be numbers"),
    ("scene name a list", SCENE + ["{d}/scene_name_list.yaml"], "'name' must be a string"),
    ("scene obstacles a mapping", SCENE + ["{d}/scene_obstacles_map.yaml"], "must be a list"),
    ("scene table a string", SCENE + ["{d}/scene_table_str.yaml"], "shape mapping"),
    ("scene object spec a number", SCENE + ["{d}/scene_spec_num.yaml"], "'spec' must be"),
    ("scene obstacle name a mapping", SCENE + ["{d}/scene_obstacle_name.yaml"],
     "name must be a string"),
    ("scene obstacle 1e200 m", SCENE + ["{d}/scene_huge_box.yaml"], "sizes are metres"),
    ("scene file of random bytes", SCENE + ["{d}/rand.stl"], "cannot parse scene"),
    ("scene hand_link a number", SCENE + ["{d}/scene_hand_link_num.yaml"], "hand_link"),
    # hands
    ("issue:ragged hand spheres", EMBED + ["--hand-spheres", "{d}/spheres_ragged.yaml"],
     "centers"),
    ("hand spheres text", EMBED + ["--hand-spheres", "{d}/spheres_text.yaml"], "centers"),
    ("hand spheres empty", EMBED + ["--hand-spheres", "{d}/spheres_empty.yaml"], "centers"),
    ("hand spheres binary", EMBED + ["--hand-spheres", "{d}/rand.stl"], "cannot parse"),
    ("hand sample spacing 1e-7", PLAN + ["--object", "sphere:0.04", "--hand",
                                         "{d}/hand_spacing_tiny.yaml"], "surface samples"),
    ("hand link spacing 1e-7", PLAN + ["--object", "sphere:0.04", "--hand",
                                       "{d}/hand_link_spacing_tiny.yaml"], "surface samples"),
    ("hand link of 100 m", PLAN + ["--object", "sphere:0.04", "--hand",
                                   "{d}/hand_link_huge.yaml"], "limit 1 m"),
    ("hand joint ratio NaN", PLAN + ["--object", "sphere:0.04", "--hand",
                                     "{d}/hand_ratio_nan.yaml"], "finite"),
    ("hand closing NaN", PLAN + ["--object", "sphere:0.04", "--hand",
                                 "{d}/hand_closing_nan.yaml"], "closing"),
    ("hand default outside limits", PLAN + ["--object", "sphere:0.04", "--hand",
                                            "{d}/hand_default_out.yaml"], "outside its limits"),
    ("hand joint limits reversed", PLAN + ["--object", "sphere:0.04", "--hand",
                                           "{d}/hand_limits_reversed.yaml"], "lower limit"),
    ("hand name a list", PLAN + ["--object", "sphere:0.04", "--hand",
                                 "{d}/hand_name_list.yaml"], "'name'"),
    ("hand eigengrasps ragged", PLAN + ["--object", "sphere:0.04", "--hand",
                                        "{d}/hand_eg_ragged.yaml"], "malformed"),
    # planner numbers
    ("issue:--steps 1000000000000", PLAN + ["--object", "sphere:0.04", "--steps",
                                            "1000000000000"], "above the limit 10,000,000"),
    ("issue:--best 1000000000", PLAN + ["--object", "sphere:0.04", "--best", "1000000000"],
     "above the limit 1,000"),
    ("issue:--restarts -3", PLAN + ["--object", "sphere:0.04", "--restarts", "-3"],
     "must not be negative"),
    ("--candidates 1000000000", PLAN + ["--object", "sphere:0.04", "--candidates",
                                        "1000000000"], "above the limit"),
    ("--restarts 1000000000 (hung)", PLAN + ["--object", "sphere:0.04", "--restarts",
                                             "1000000000"], "above the limit 100"),
    ("--chains 1000000 (hung)", PLAN + ["--object", "sphere:0.04", "--chains", "1000000"],
     "above the limit 256"),
    ("--processes 0", PLAN + ["--object", "sphere:0.04", "--processes", "0"], "at least 1"),
    ("--seed -1e19", PLAN + ["--object", "sphere:0.04", "--seed", "-1e19"], "not an integer"),
    ("--seed -5", PLAN + ["--object", "sphere:0.04", "--seed", "-5"], "must not be negative"),
    ("--steps 1.5", PLAN + ["--object", "sphere:0.04", "--steps", "1.5"], "not an integer"),
    # outputs
    ("plan -o into a missing folder", PLAN + ["--object", "sphere:0.04", "-o",
                                              "{d}/nodir/g.json"], "does not exist"),
    ("plan -o under a file", PLAN + ["--object", "sphere:0.04", "-o", "{d}/rand.stl/g.json"],
     "not a folder"),
    ("plan -o a folder", PLAN + ["--object", "sphere:0.04", "-o", "{d}"], "is a directory"),
    ("plan -o in /proc", PLAN + ["--object", "sphere:0.04", "-o", "/proc/g.json"],
     "cannot write"),
    ("plan --plot-energy .bin", PLAN + ["--object", "sphere:0.04", "-o", "{d}/g.json",
                                        "--plot-energy", "{d}/e.bin"], "picture format"),
    ("plan --plot-energy in a missing folder", PLAN + ["--object", "sphere:0.04", "-o",
                                                       "{d}/g.json", "--plot-energy",
                                                       "{d}/nodir/e.png"], "does not exist"),
    ("scene plan -o into a missing folder", SCENE + ["{d}/scene_ok.yaml", "-o",
                                                     "{d}/nodir/g.json"], "does not exist"),
    ("reach build -o into a missing folder", BUILD + ["{d}/nodir/x.reach"], "does not exist"),
    ("reach build -o a folder", BUILD + ["{d}"], "is a directory"),
    ("reach build -o under a file", BUILD + ["{d}/rand.stl/x.reach"], "not a folder"),
    ("reach build -o in /proc", BUILD + ["/proc/x.reach"], "cannot write"),
    ("reach build --workers 0", BUILD + ["{d}/w.reach", "--workers", "0"], "at least 1"),
    ("reach build --workers -1", BUILD + ["{d}/w.reach", "--workers", "-1"], "at least 1"),
    ("reach build --ratio nan", BUILD + ["{d}/w.reach", "--ratio", "nan"], "finite"),
    ("reach sdf -o a folder", ["reach", "sdf", "{m}", "-o", "{d}"], "is a directory"),
    ("reach sdf -o into a missing folder", ["reach", "sdf", "{m}", "-o", "{d}/nodir/x.reach"],
     "does not exist"),
    ("reach sdf -o in /proc", ["reach", "sdf", "{m}", "-o", "/proc/x.reach"], "cannot write"),
    ("reach sdf --ratio 1e300", ["reach", "sdf", "{m}", "--ratio", "1e300", "-o",
                                 "{d}/x.reach"], "outside [0.001, 1000]"),
    ("reach sdf --ratio 1e-300", ["reach", "sdf", "{m}", "--ratio", "1e-300", "--method",
                                  "fmm", "-o", "{d}/x.reach"], "outside [0.001, 1000]"),
    ("reach embed -o into a missing folder", EMBED[:-1] + ["{d}/nodir/e.reach"],
     "does not exist"),
    ("reach embed --margin 1e300", EMBED + ["--margin", "1e300"], "beyond +-1e6"),
    ("reach plot -o .bin", ["reach", "plot", "{m}", "--z", "0.5", "-o", "{d}/p.bin"],
     "picture format"),
    ("reach plot -o into a missing folder", ["reach", "plot", "{m}", "--z", "0.5", "-o",
                                             "{d}/nodir/p.png"], "does not exist"),
    ("reach plot -o a folder", ["reach", "plot", "{m}", "--z", "0.5", "-o", "{d}/sub.png"],
     "is a directory"),
    ("reach plot --roll 1e300", ["reach", "plot", "{m}", "--z", "0.5", "--roll", "1e300",
                                 "-o", "{d}/p.png"], "beyond +-1e6"),
    # other commands
    ("ik --rpy 1e300", ["ik", "--robot", "fetch", "--xyz", "0.7", "0", "0.9", "--rpy",
                        "1e300", "0", "0"], "beyond +-1e6"),
    ("ik --seed -1", ["ik", "--robot", "fetch", "--xyz", "0.7", "0", "0.9", "--seed", "-1"],
     "must not be negative"),
    ("rank a binary file", ["rank", "{d}/rand.stl", "--scene", "{d}/scene_ok.yaml"],
     "not a JSON text"),
    ("rank a list of strings", ["rank", "{d}/grasps_str.json", "--scene",
                                "{d}/scene_ok.yaml"], "4x4"),
    ("rank a non-rigid pose", ["rank", "{d}/grasps_scaled.json", "--scene",
                               "{d}/scene_ok.yaml"], "rigid transform"),
    ("rank epsilon a string", ["rank", "{d}/grasps_eps.json", "--scene", "{d}/scene_ok.yaml"],
     "epsilon"),
    ("rank --threshold nan", ["rank", "{d}/grasps_ok.json", "--scene", "{d}/scene_ok.yaml",
                              "--threshold", "nan"], "finite"),
    ("rank -o into a missing folder", ["rank", "{d}/grasps_ok.json", "--scene",
                                       "{d}/scene_ok.yaml", "-o", "{d}/nodir/r.json"],
     "does not exist"),
    ("scenes --robot unknown", ["scenes", "--robot", "nope"], "unknown robot"),
    ("plan --hand ''", PLAN + ["--object", "sphere:0.04", "--hand", ""], "unknown hand ''"),
    ("plan --energy ''", PLAN + ["--object", "sphere:0.04", "--energy", ""], "unknown energy"),
    ("plan --material ''", PLAN + ["--object", "sphere:0.04", "--material", ""],
     "unknown material ''"),
    ("plan -o ''", PLAN + ["--object", "sphere:0.04", "-o", ""], "not a file name"),
    ("no command", [], "required"),
]


@pytest.fixture(scope="module")
def files(tmp_path_factory, coarse_reach):
    d = tmp_path_factory.mktemp("bad")
    meshes(d)
    urdfs(d)
    write_hands(d)
    (d / "sub.png").mkdir()
    spec = preset("test-coarse")
    shell = shell_map(spec)
    idx = np.flatnonzero(shell)[:10]
    m = ReachabilityMap(spec, shell, joint_indices=idx,
                        joint_values=np.arange(20, dtype=np.float32).reshape(10, 2),
                        joint_names=["a", "b"], robot="fetch", model_hash="f00d").with_sdf()
    save(m, d / "m.reach")
    maps(d, d / "m.reach")
    (d / "fetch").mkdir()
    maps(d / "fetch", coarse_reach)
    np.save(d / "poses_str.npy", np.array([["a"] * 6] * 2))
    np.save(d / "poses_complex.npy", np.ones((3, 6), complex))
    np.savez(d / "poses.npz", a=np.zeros((3, 6)))
    np.save(d / "poses_1d.npy", np.zeros(6))
    np.save(d / "poses_int.npy", np.zeros((2, 6), dtype=np.int64))
    np.save(d / "poses_big.npy", np.full((2, 6), 1e300))
    (d / "obstacles_flat.yaml").write_text("- {type: mesh, path: flat.stl, xyz: [0.5, 0, 0.5]}\n")
    (d / "obstacles.yaml").write_text("- {type: box, size: [0.1, 0.1, 0.1], xyz: [0.5, 0, 0.5]}\n")
    for name, body in {"ragged": "centers: [[0, 0], [0, 0, 0]]\nradii: [0.1, 0.1]\n",
                       "text": "centers: abc\nradii: [0.1]\n",
                       "empty": "centers: []\nradii: []\n"}.items():
        (d / f"spheres_{name}.yaml").write_text(body)
    eye = np.eye(4).tolist()
    for name, data in {"ok": [eye], "str": ["a"], "scaled": [(2 * np.eye(4)).tolist()],
                       "eps": [{"pose_object": eye, "epsilon": "abc"}]}.items():
        (d / f"grasps_{name}.json").write_text(json.dumps(data))
    base = scene_dict(coarse_reach)
    obj = base["object"]
    box = {"type": "box", "size": [0.06, 0.06, 0.2], "xyz": [0.62, 0.3, 0.7]}
    scenes = {
        "ok": {},
        "xyz_abc": {"object": dict(obj, xyz="abc")},
        "xyz_map": {"object": dict(obj, xyz={"x": 1})},
        "scale_abc": {"obstacles": [{"type": "mesh", "path": "cube.stl", "scale": "abc"}]},
        "size_abc": {"obstacles": [dict(box, size="abc")]},
        "radius_abc": {"obstacles": [{"type": "sphere", "radius": "abc"}]},
        # the box's centre is 7 cm from the object's origin, outside the cylinder
        "overlap": {"obstacles": [{"type": "box", "name": "ov", "size": [0.1, 0.1, 0.3],
                                   "xyz": [0.72, 0.1, 0.75]}]},
        "inside": {"obstacles": [{"type": "sphere", "name": "in", "radius": 0.01,
                                  "xyz": [0.65, 0.1, 0.75]}]},
        "sunk": {"object": dict(obj, xyz=[0.65, 0.1, 0.592])},  # 8 mm into the table
        "far": {"object": dict(obj, xyz=[1e308, 0, 0.6])},
        "name_list": {"name": [1, 2]},
        "obstacles_map": {"obstacles": {"a": 1}},
        "table_str": {"table": "abc"},
        "spec_num": {"object": dict(obj, spec=5)},
        "obstacle_name": {"obstacles": [dict(box, name={"a": 1})]},
        "huge_box": {"obstacles": [dict(box, size=[1e200, 1e200, 1e200], xyz=[5, 5, 5])]},
        "hand_link_num": {"hand_link": 5},
        "obstacle_mm": {"obstacles": [{"type": "mesh", "path": "mm_cube.stl",
                                       "xyz": [3, 3, 3]}]},
        "obstacle_flat": {"obstacles": [{"type": "mesh", "path": "flat.stl",
                                         "xyz": [0.6, 0.3, 0.7]}]},
        "obstacle_rand": {"obstacles": [{"type": "mesh", "path": "rand.stl",
                                         "xyz": [0.6, 0.3, 0.7]}]},
        "nan_map": {"reachability": str(d / "fetch" / "a_nan_sdf.reach")},
        "build_list_map": {"reachability": str(d / "fetch" / "h_build_list.reach")},
    }
    for name, over in scenes.items():
        write_scene(d / f"scene_{name}.yaml", {**base, **over})
    return d, coarse_reach


def run(capsys, argv):
    rc = main(argv)
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.mark.parametrize("argv,fragment", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_input_is_one_clean_line(files, capsys, argv, fragment):
    d, fetch = files
    argv = [a.format(d=d, m=d / "m.reach", fetch=fetch) for a in argv]
    rc, out, err = run(capsys, argv)
    lines = err.strip().splitlines()
    assert rc == 2, (rc, out, err)
    assert len(lines) == 1 and "Traceback" not in err, err
    assert lines[0].startswith("reachgrasp"), err
    assert fragment in lines[0], lines[0]

