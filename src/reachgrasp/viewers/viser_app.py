"""The browser view of a :class:`~reachgrasp.viewers.scene_view.SceneView`, served by viser.

Scene nodes (names are stable; tests and tools rely on them):

* ``/robot/<link>``: one mesh per robot link, posed at the selected grasp's arm configuration;
* ``/object``; ``/world/table``, ``/world/obstacles/<name>``, ``/world/fixtures/<name>``;
* ``/grasps/<k>`` (k = 000, 001, ...): the hand at grasp k's pose and joint values, one merged
  mesh per grasp, coloured by state; the selected one opaque, the others translucent;
* ``/selected/approach`` (pre-grasp to grasp), ``/selected/path`` (hand along the planned arm
  path, with an execution file), ``/reach/slice`` (with a reachability map), ``/floor``.

The GUI has a grasp slider, previous / next buttons, a "play arm path" button and toggles.
The server binds ``127.0.0.1`` unless told otherwise.
"""

from __future__ import annotations

import contextlib
import io
import logging
import threading
import time

import numpy as np

from reachgrasp.transforms import matrix_to_quat
from reachgrasp.viewers.scene_view import CAMERA_FOV, STATUS_COLORS, STATUS_TEXT, SceneView

__all__ = ["ViewApp", "served_nodes"]

UNSELECTED_OPACITY = 0.15
PLAY_SECONDS = 3.0
DYNAMIC_NODES = ("/selected/approach", "/selected/path", "/reach/slice")


def _wxyz(T: np.ndarray) -> np.ndarray:
    x, y, z, w = matrix_to_quat(np.asarray(T, float)[:3, :3])
    return np.array([w, x, y, z])


def _ancestors(name: str) -> list[str]:
    """``/a/b/c`` -> ``["/a", "/a/b"]``."""
    parts = name.strip("/").split("/")
    return ["/" + "/".join(parts[:k]) for k in range(1, len(parts))]


def _slice_colors(values: np.ndarray) -> np.ndarray:
    """Blue where reachable (SDF > 0), red where not; paler near the boundary."""
    t = np.clip(np.abs(values) / 3.0, 0.15, 1.0)[:, None]
    blue, red, white = np.array([30, 90, 220]), np.array([215, 40, 40]), np.full(3, 245)
    c = np.where(values[:, None] > 0, blue, red)
    return (white + t * (c - white)).astype(np.uint8)


def served_nodes(server) -> dict[str, str]:
    """Scene node names and message types that ``server`` replays to a new browser.

    Decodes viser's scene serialization (zstd frame of: 8-byte length, msgpack metadata).
    """
    import msgspec
    import zstandard

    raw = server.get_scene_serializer().serialize()
    inner = zstandard.ZstdDecompressor().decompress(raw[8:], max_output_size=1 << 31)
    n = int.from_bytes(inner[:8], "little")
    meta = msgspec.msgpack.decode(inner[8:8 + n])
    out: dict[str, str] = {}
    for _, msg in meta["messages"]:
        name, kind = msg.get("name"), msg.get("type", "")
        if kind == "RemoveSceneNodeMessage":
            out.pop(name, None)
        elif isinstance(name, str) and kind.endswith("Message") and "props" in msg:
            out[name] = kind
    return out


class ViewApp:
    """A viser server showing one :class:`SceneView` (see module docstring for the nodes)."""

    def __init__(self, view: SceneView, host: str = "127.0.0.1", port: int = 8080,
                 select: int | None = 0):
        from reachgrasp.optional import require

        viser = require("viser", "the scene view")

        logging.getLogger("websockets").setLevel(logging.CRITICAL)
        with contextlib.redirect_stdout(io.StringIO()):  # viser prints a banner; we print the URL
            self.server = viser.ViserServer(host=host, port=port, label="reachgrasp",
                                            verbose=False)
        self._lock = threading.RLock()
        self._play_stop = threading.Event()
        self._player: threading.Thread | None = None
        self.view: SceneView | None = None
        self.selected: int | None = None
        self._nodes: list = []
        sc = self.server.scene
        sc.set_up_direction("+z")
        sc.configure_default_lights(enabled=True, cast_shadow=False)
        # No environment map: building one costs a software renderer tens of seconds.
        sc.configure_environment_map(None)
        sc.add_light_ambient("/lights/ambient", intensity=1.0)
        sc.add_light_hemisphere("/lights/sky", intensity=1.0)
        self.load(view, select)

    # ------------------------------------------------------------------ lifecycle
    def current_view(self) -> SceneView:
        """The loaded view (one is always loaded after construction)."""
        if self.view is None:
            raise RuntimeError("no view loaded")
        return self.view

    @property
    def url(self) -> str:
        host = self.server.get_host()
        host = "127.0.0.1" if host in ("0.0.0.0", "") else host
        return f"http://{host}:{self.server.get_port()}/"

    def close(self) -> None:
        self.stop_playing()
        with contextlib.redirect_stdout(io.StringIO()):
            self.server.stop()

    # ------------------------------------------------------------------ building
    def load(self, view: SceneView, select: int | None = 0) -> None:
        """Show ``view`` (replacing what was shown), grasp ``select`` selected."""
        if select is not None and view.n_grasps and not (0 <= select < view.n_grasps):
            from reachgrasp.errors import InputError

            raise InputError(f"grasp {select} out of range (the file has {view.n_grasps})")
        self.stop_playing()
        with self._lock, self.server.atomic():
            sc = self.server.scene
            # Nodes are re-added under their names (viser then re-sends their poses, which a
            # live browser would otherwise keep from the old node); the rest are removed.
            old = {h.name: h for h in self._nodes}
            self._nodes = []
            for name in DYNAMIC_NODES:
                sc.remove_by_name(name)
            self.server.gui.reset()
            self.view = view
            if view.floor:
                self._add(sc.add_grid("/floor", width=4.0, height=4.0, cell_size=0.25,
                                      section_size=1.0))
            self._robot = []
            if view.robot is not None:
                for p in view.robot.links:
                    self._robot.append(self._add(sc.add_mesh_simple(
                        p.name, p.vertices, p.faces, color=p.color)))
            for p in view.parts:
                self._add(sc.add_mesh_simple(
                    p.name, np.asarray(p.vertices, np.float32), np.asarray(p.faces, np.uint32),
                    color=p.color, opacity=p.opacity, wxyz=_wxyz(p.pose),
                    position=p.pose[:3, 3]))
            self._grasps = []
            for k in range(view.n_grasps):
                T = view.grasp_poses[k]
                self._grasps.append(self._add(sc.add_mesh_simple(
                    f"/grasps/{k:03d}", view.hand_vertices[k], view.hand_faces,
                    color=view.color(k), opacity=UNSELECTED_OPACITY, wxyz=_wxyz(T),
                    position=T[:3, 3])))
            kept = {h.name for h in self._nodes}
            for name, h in old.items():
                if name not in kept:
                    h.remove()
            # group frames (``/robot``, ``/world/obstacles``, ...) left without children
            needed = {a for n in kept for a in _ancestors(n)}
            for a in sorted({a for n in old for a in _ancestors(n)} - needed, reverse=True):
                sc.remove_by_name(a)
            self._build_gui(view)
            eye, look = view.camera()
            self.server.initial_camera.position = eye
            self.server.initial_camera.look_at = look
            self.server.initial_camera.up = (0.0, 0.0, 1.0)
            self.server.initial_camera.fov = CAMERA_FOV
            self.selected = None
            self.select(select if view.n_grasps else None)

    def _add(self, handle):
        self._nodes.append(handle)
        return handle

    def _build_gui(self, view: SceneView) -> None:
        gui = self.server.gui
        gui.add_markdown(f"**{view.title}**: {view.n_grasps} grasps")
        n = view.n_grasps
        self._slider = None
        if n > 1:
            slider = gui.add_slider("grasp", 0, n - 1, 1, 0)
            self._slider = slider

            @slider.on_update
            def _(_ev) -> None:
                self.select(int(slider.value))

            prev, nxt = gui.add_button("previous"), gui.add_button("next")
            prev.on_click(lambda _ev: self._step(-1))
            nxt.on_click(lambda _ev: self._step(+1))
        self._info = gui.add_markdown("")
        self._show_all = gui.add_checkbox("show all grasps", True)
        self._show_all.on_update(lambda _ev: self._refresh_grasps())
        if view.execution is not None:
            play = gui.add_button("play arm path")
            @play.on_click
            def _play(_ev) -> None:
                self.play()
        if view.field is not None:
            self._show_slice = gui.add_checkbox("reachability slice", True)
            self._show_slice.on_update(lambda _ev: self._refresh_slice())
        legend = [f"<span style='color:rgb{STATUS_COLORS[k]}'>&#9632;</span> {STATUS_TEXT[k]}"
                  for k in STATUS_COLORS]
        gui.add_markdown("<br>".join(legend))

    # ------------------------------------------------------------------ selection
    def _step(self, d: int) -> None:
        if self.view is None or not self.view.n_grasps:
            return
        i = ((self.selected or 0) + d) % self.view.n_grasps
        if self._slider is not None:
            self._slider.value = i  # type: ignore[misc]  # fires select through on_update
        self.select(i)

    def select(self, i: int | None) -> None:
        """Select grasp ``i``: arm at its configuration, hand opaque, approach and path drawn."""
        view = self.current_view()
        if i is not None and not (0 <= i < view.n_grasps):
            from reachgrasp.errors import InputError

            raise InputError(f"grasp {i} out of range (the file has {view.n_grasps})")
        if i == self.selected and i is not None:
            return
        self.stop_playing()
        with self._lock, self.server.atomic():
            self.selected = i
            sc = self.server.scene
            self._refresh_grasps()
            if view.robot is not None:
                q, own = view.arm_q(i)
                self._pose_robot(q)
            else:
                own = False
            if i is not None:
                seg = view.approach_line(i)[None]
                sc.add_line_segments("/selected/approach", seg, (20, 20, 20), thickness=0.004)
                path = view.hand_path(i)
                if path is not None and len(path) > 1:
                    pts = np.stack([path[:-1], path[1:]], axis=1)
                    sc.add_line_segments("/selected/path", pts, (40, 40, 40), thickness=0.003)
                else:
                    sc.remove_by_name("/selected/path")
            self._refresh_slice()
            self._info.content = self._describe(i, own)

    def _describe(self, i: int | None, own: bool) -> str:
        view = self.current_view()
        if i is None:
            return "no grasps"
        g = view.grasps[i]
        lines = [f"grasp **{i}**: {STATUS_TEXT[view.status(i)]}",
                 f"epsilon {g.epsilon:.3f}, energy {g.energy:.2f}"]
        if g.sdf is not None:
            lines.append(f"reachability SDF {g.sdf:.2f} cells")
        if view.robot is not None:
            lines.append("arm at the grasp's IK solution" if own else
                         "arm at rest (the grasp has no IK solution)")
        return "<br>".join(lines)

    def _refresh_grasps(self) -> None:
        show_all = bool(self._show_all.value)
        for k, h in enumerate(self._grasps):
            sel = k == self.selected
            h.visible = sel or show_all
            h.opacity = None if sel else UNSELECTED_OPACITY

    def _refresh_slice(self) -> None:
        view = self.current_view()
        if view.field is None:
            return
        if not self._show_slice.value:
            self.server.scene.remove_by_name("/reach/slice")
            return
        P, v = view.slice_points(self.selected)
        self.server.scene.add_point_cloud("/reach/slice", P.astype(np.float32),
                                          _slice_colors(v), point_size=0.008,
                                          point_shape="circle")

    def _pose_robot(self, q: np.ndarray) -> None:
        robot = self.current_view().robot
        if robot is None:
            return
        T = robot.link_poses(q)
        for h, Tk in zip(self._robot, T, strict=True):
            h.wxyz = _wxyz(Tk)
            h.position = Tk[:3, 3]

    # ------------------------------------------------------------------ playback
    def play(self, i: int | None = None, seconds: float = PLAY_SECONDS) -> bool:
        """Move the arm along grasp ``i``'s planned path (default: the selected grasp) in a
        background thread; False when that grasp has no path."""
        i = self.selected if i is None else i
        path = self.current_view().arm_path(i) if i is not None else None
        if path is None:
            return False
        self.stop_playing()
        self._play_stop.clear()
        if len(path) < 2:
            with self._lock, self.server.atomic():
                self._pose_robot(path[0])
            return True

        def run() -> None:
            steps = max(2, int(seconds * 30))
            s = np.linspace(0, len(path) - 1, steps)
            for t in s:
                if self._play_stop.is_set():
                    return
                k = min(int(t), len(path) - 2)
                q = path[k] + (t - k) * (path[k + 1] - path[k])
                with self._lock, self.server.atomic():
                    self._pose_robot(q)
                time.sleep(seconds / steps)

        self._player = threading.Thread(target=run, daemon=True)
        self._player.start()
        return True

    def stop_playing(self) -> None:
        if self._player is not None and self._player.is_alive():
            self._play_stop.set()
            self._player.join(timeout=2.0)
        self._player = None
