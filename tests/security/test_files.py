"""File access by allow-list: 403 naming the field, never content, never existence; scenes
keyed by resolved path and content hash, in a bounded store."""

from __future__ import annotations

import os

import pytest
import yaml
from scene_helpers import scene_file

from reachgrasp.service.files import FileAccess, Forbidden, redact, scene_paths

SECRET = "hunter2-db-password"


@pytest.fixture(scope="module")
def private(tmp_path_factory):
    """A private YAML outside the allowed folders, and one inside them."""
    d = tmp_path_factory.mktemp("private")
    f = d / "secret.yaml"
    f.write_text(yaml.safe_dump({"db_password": SECRET, "robot": "fetch"}))
    return f


@pytest.mark.parametrize("path", ["/etc/shadow", "/etc/passwd", "../../etc/passwd",
                                  "/proc/self/environ", "/nonexistent/x.yaml",
                                  "/etc/./././passwd", "//etc//passwd"])
def test_a_scene_path_outside_the_allow_list_gets_403(client, path):
    st, body = client.call("POST", "/plan", {"scene": path, "steps": 100})
    assert st == 403
    assert body["error"] == ("'scene': the path is outside the server's data folders "
                             "(--data-dir)")  # the same words whether the file exists or not


def test_private_yaml_outside_is_403_without_content(client, private):
    st, body = client.call("POST", "/plan", {"scene": str(private)})
    assert st == 403 and SECRET not in str(body)


def test_a_symlink_inside_the_allow_list_to_a_file_outside_gets_403(client, data_dir,
                                                                     private):
    link = data_dir / "link.yaml"
    if not link.exists():
        os.symlink(private, link)
    st, body = client.call("POST", "/plan", {"scene": str(link)})
    assert st == 403 and SECRET not in str(body)
    up = data_dir / "up"
    if not up.exists():
        os.symlink("/etc", up)
    st, _ = client.call("POST", "/plan", {"scene": str(up / "passwd")})
    assert st == 403


def test_a_private_yaml_inside_the_allow_list_is_not_echoed(client, data_dir):
    f = data_dir / "wrong.yaml"
    f.write_text(yaml.safe_dump({"robot": "fetch", "hand": {"db_password": SECRET},
                                 "object": {"spec": SECRET}}))
    st, body = client.call("POST", "/plan", {"scene": str(f)})
    assert 400 <= st < 500 and SECRET not in str(body), body
    f.write_text(yaml.safe_dump({"db_password": SECRET}))
    st, body = client.call("POST", "/plan", {"scene": str(f)})
    assert st == 400 and SECRET not in str(body) and "another robot" in body["error"]
    f.write_text(f"robot: fetch\nname: [{SECRET}\n")  # not YAML
    st, body = client.call("POST", "/plan", {"scene": str(f)})
    assert st == 400 and SECRET not in str(body)


@pytest.mark.parametrize("over", [
    {"robot": "fetch", "hand": "/etc/hand.yaml"},
    {"robot": "fetch", "reachability": "/etc/map.reach"},
    {"robot": "fetch", "reachability": "../../../etc/grid.yaml"},
    {"robot": "fetch", "object": {"spec": "/etc/passwd", "xyz": [0.6, 0, 0.7]}},
    {"robot": "fetch", "object": {"spec": "ycb:../../../../etc/x", "xyz": [0.6, 0, 0.7]}},
    {"robot": "fetch", "obstacles": [{"type": "mesh", "path": "/etc/shadow"}]},
    {"robot": "fetch", "table": {"type": "mesh", "path": "/root/x.stl"}},
])
def test_every_path_inside_an_inline_scene_is_checked(client, over):
    scene = {"name": "x", "hand": "fetch_gripper",
             "object": {"spec": "cylinder:0.03:0.2", "xyz": [0.6, 0, 0.7]}, **over}
    st, body = client.call("POST", "/plan", {"scene": scene})
    assert st == 403 and "'scene." in body["error"], body


def test_a_mesh_obstacle_outside_is_refused(client, data_dir):
    sid = client.call("POST", "/scenes", {"scene": str(data_dir / "scene.yaml"),
                                          "id": "mesh-check"})[1]["id"]
    st, body = client.call("POST", f"/scenes/{sid}/obstacles",
                           {"type": "mesh", "name": "m", "path": "/etc/passwd"})
    assert st == 403 and "'path'" in body["error"]


def test_200_spellings_of_one_path_are_one_scene(service, data_dir):
    client, app, _ = service
    real = data_dir / "scene.yaml"
    spellings = [str(data_dir) + "/." * i + "/scene.yaml" for i in range(1, 101)] + \
        [str(data_dir) + "//" * i + "scene.yaml" for i in range(1, 101)]
    ids = set()
    for s in spellings:
        st, body = client.call("POST", "/plan", {"scene": s, "steps": 50, "best": 1,
                                                 "select": "energy"})
        assert st == 200, body
        ids.add(body["service"]["scene_id"])
    assert ids == {str(real.resolve())}
    keys = [k for k in app.state._scenes if k.endswith("scene.yaml")]
    assert keys == [str(real.resolve())]


def test_an_edited_scene_file_is_seen(client, tmp_path_factory, data_dir, coarse_reach):
    d = data_dir / "edited"
    d.mkdir(exist_ok=True)
    f = scene_file(d, coarse_reach)
    one = client.call("POST", "/scenes", {"scene": str(f), "id": "ed"})[1]
    scene_file(d, coarse_reach, obstacles=[])  # same path, new content
    two = client.call("POST", "/scenes", {"scene": str(f), "id": "ed"})[1]
    assert one["obstacles"] == ["b"] and two["obstacles"] == []


def test_kept_scenes_stay_within_the_byte_budget(data_dir, coarse_reach):
    from reachgrasp.service.limits import ServiceLimits
    from reachgrasp.service.state import ServiceState

    st = ServiceState("fetch", FileAccess([data_dir, coarse_reach.parent]),
                      ServiceLimits(scene_bytes=1))
    path = str(data_dir / "scene.yaml")
    for i in range(3):
        st.add(path, f"k{i}")
    assert st.ids() == ["k2"]  # only the newest fits; the older were dropped
    st = ServiceState("fetch", FileAccess([data_dir, coarse_reach.parent]),
                      ServiceLimits(max_scenes=3))  # the file's own entry, k2, k3
    for i in range(4):
        st.add(path, f"k{i}")
    assert st.ids() == ["k2", "k3"]
    assert 0 < st.kept_bytes() < 500e6


def test_delete_forgets_a_scene(client, data_dir):
    client.call("POST", "/scenes", {"scene": str(data_dir / "scene.yaml"), "id": "gone"})
    assert "gone" in client.call("GET", "/scenes")[1]["scenes"]
    assert client.call("DELETE", "/scenes/gone")[0] == 200
    assert "gone" not in client.call("GET", "/scenes")[1]["scenes"]
    assert client.call("DELETE", "/scenes/gone")[0] == 404


def test_redact_drops_quoted_values():
    msg = "shape needs a 'type' (box, mesh): got {'db_password': 'hunter2'}"
    assert "hunter2" not in redact(msg) and "shape needs a" in redact(msg)
    assert redact("scene 'name' must be a string, got [1, 2]") == \
        "scene ... must be a string"


def test_the_check_is_lexical_after_resolving(tmp_path):
    acc = FileAccess([tmp_path], defaults=False)
    assert acc.check("f", tmp_path / "a" / ".." / "b.yaml") == (tmp_path / "b.yaml").resolve()
    assert acc.check("f", "b.yaml", base=tmp_path) == (tmp_path / "b.yaml").resolve()
    for bad in [tmp_path / ".." / "x", "/", "", "a\x00b"]:
        with pytest.raises(Forbidden, match="'f'"):
            acc.check("f", bad)


def test_scene_paths_names_every_file_field():
    d = {"robot": "r.yaml", "hand": "h.yml", "reachability": "m.reach",
         "object": {"spec": "o.stl"}, "table": {"type": "mesh", "path": "t.stl"},
         "obstacles": [{"type": "box"}, {"type": "mesh", "path": "o2.obj"}]}
    assert [f for f, _ in scene_paths(d)] == [
        "scene.robot", "scene.hand", "scene.reachability", "scene.object.spec",
        "scene.table.path", "scene.obstacles[1].path"]
    assert scene_paths({"robot": "fetch", "object": {"spec": "ycb:006_mustard_bottle"},
                        "reachability": "test-coarse"}) == []


def test_files_inside_the_allow_list_named_by_a_request_are_not_echoed(client, data_dir):
    bad_mesh = data_dir / "bad.stl"
    bad_mesh.write_text(f"solid {SECRET}\nfacet normal {SECRET}\n")
    sid = client.call("POST", "/scenes", {"scene": str(data_dir / "scene.yaml"),
                                          "id": "echo-check"})[1]["id"]
    st, body = client.call("POST", f"/scenes/{sid}/obstacles",
                           {"type": "mesh", "name": "m", "path": str(bad_mesh)})
    assert 400 <= st < 500 and SECRET not in str(body), body
    hand = data_dir / "hand.yaml"
    hand.write_text(yaml.safe_dump({"name": SECRET, "links": {"x": SECRET}}))  # no joints
    scene = {"robot": "fetch", "hand": str(hand), "hand_link": "wrist_roll_link",
             "object": {"spec": "cylinder:0.03:0.2", "xyz": [0.6, 0, 0.7]}}
    st, body = client.call("POST", "/plan", {"scene": scene})
    assert 400 <= st < 500 and SECRET not in str(body), body
    assert "'joints'" not in body["error"]  # redacted: the quoted parts are gone
