"""Pictures of the scene view without a screen: headless Chromium renders the viser client.

:func:`render_png` is the one-call API (used by ``reachgrasp view --screenshot`` and by
reports): it builds the view, serves it on ``127.0.0.1`` on a free port, opens it in
headless Chromium (software WebGL through SwiftShader), has the browser render the 3-D canvas
from the view's camera and writes the PNG atomically. :class:`SceneRenderer` keeps one server
and one browser open for many pictures.

Chromium is found as ``$REACHGRASP_CHROMIUM``, else ``chromium`` / ``chromium-browser`` /
``google-chrome`` on ``PATH`` (Debian: ``apt-get install chromium``).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from reachgrasp.errors import ReachgraspError
from reachgrasp.transforms import matrix_to_quat

if TYPE_CHECKING:
    from reachgrasp.viewers.viser_app import ViewApp

__all__ = ["BrowserError", "find_chromium", "HeadlessBrowser", "SceneRenderer", "render_png",
           "camera_wxyz", "write_png"]

#: Flags for a headless Chromium on a machine without a GPU or network: software WebGL, no
#: first-run work, and no connections anywhere but the view's own server (background
#: services off, and every host name but the loopback address left unresolved).
CHROMIUM_FLAGS = ["--headless=new", "--no-sandbox", "--use-angle=swiftshader",
                  "--enable-unsafe-swiftshader", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update",
                  "--disable-sync", "--disable-extensions", "--disable-default-apps",
                  "--disable-domain-reliability", "--disable-breakpad", "--no-pings",
                  "--disable-client-side-phishing-detection", "--metrics-recording-only",
                  "--disable-features=AutofillServerCommunication,OptimizationHints,"
                  "OptimizationGuideModelDownloading,OptimizationHintsFetching,Translate,"
                  "MediaRouter,AccountConsistency,SigninInterception",
                  "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
                  "--mute-audio", "--hide-scrollbars"]


class BrowserError(ReachgraspError):
    """Headless Chromium is missing, or did not load or render the view."""


def find_chromium() -> str | None:
    """Path of a Chromium executable, or None."""
    env = os.environ.get("REACHGRASP_CHROMIUM")
    if env:
        return env if shutil.which(env) or Path(env).is_file() else None
    for name in ("chromium", "chromium-browser", "google-chrome"):
        p = shutil.which(name)
        if p:
            return p
    return None


def camera_wxyz(eye: np.ndarray, look_at: np.ndarray, up=(0.0, 0.0, 1.0)) -> np.ndarray:
    """viser camera orientation (w, x, y, z) looking from ``eye`` at ``look_at`` (OpenCV
    camera axes: z forward, y down)."""
    z = np.asarray(look_at, float) - np.asarray(eye, float)
    z /= np.linalg.norm(z)
    u = np.asarray(up, float)
    y = -(u - np.dot(u, z) * z)
    y /= np.linalg.norm(y)
    x = np.cross(y, z)
    qx, qy, qz, qw = matrix_to_quat(np.stack([x, y, z], axis=1))
    return np.array([qw, qx, qy, qz])


def write_png(image: np.ndarray, path: str | Path) -> Path:
    """Write an ``(H, W, 3|4)`` uint8 image as PNG, atomically
    (:func:`reachgrasp.fileio.atomic_write`); missing folders are made."""
    from PIL import Image

    from reachgrasp.fileio import atomic_write

    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    with atomic_write(p, "wb", what="picture") as fh:
        Image.fromarray(np.ascontiguousarray(image)).save(fh, format="PNG")
    return p


class HeadlessBrowser:
    """A headless Chromium showing ``url`` until :meth:`close` (a context manager)."""

    def __init__(self, url: str, width: int = 1024, height: int = 768,
                 chromium: str | None = None, extra_flags: tuple[str, ...] = ()):
        exe = chromium or find_chromium()
        if exe is None:
            raise BrowserError("Chromium not found (install it: apt-get install chromium; or "
                               "set REACHGRASP_CHROMIUM)")
        self._profile = tempfile.mkdtemp(prefix="reachgrasp-chromium-")
        self._log = open(Path(self._profile) / "stderr.log", "w+b")  # noqa: SIM115
        cmd = [exe, *CHROMIUM_FLAGS, *extra_flags, f"--user-data-dir={self._profile}",
               f"--window-size={int(width)},{int(height)}", url]
        try:
            self.proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL,
                                         stdout=subprocess.DEVNULL, stderr=self._log)
        except OSError as exc:
            self._cleanup()
            raise BrowserError(f"cannot start Chromium ({exe}): {exc}") from None

    def log_tail(self, n: int = 300) -> str:
        self._log.flush()
        self._log.seek(0)
        text = self._log.read().decode(errors="replace").strip()
        return " | ".join(text[-n:].splitlines()[-3:])

    def alive(self) -> bool:
        return self.proc.poll() is None

    def close(self) -> None:
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout=5)
        self._cleanup()

    def _cleanup(self) -> None:
        self._log.close()
        shutil.rmtree(self._profile, ignore_errors=True)

    def __enter__(self) -> HeadlessBrowser:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class SceneRenderer:
    """One viser server and one headless browser for many pictures (a context manager).

    ``render(view, select, out_path)`` shows ``view`` with grasp ``select`` selected and
    writes what the browser renders from the view's camera.
    """

    def __init__(self, width: int = 1024, height: int = 768, timeout: float = 90.0,
                 extra_flags: tuple[str, ...] = ()):
        self.width, self.height, self.timeout = int(width), int(height), float(timeout)
        self.extra_flags = tuple(extra_flags)
        self.app: ViewApp | None = None
        self.browser: HeadlessBrowser | None = None
        self.client: Any = None

    def _start(self, view, select) -> None:
        from reachgrasp.viewers.viser_app import ViewApp

        app = self.app = ViewApp(view, host="127.0.0.1", port=0, select=select)
        browser = self.browser = HeadlessBrowser(app.url, self.width, self.height,
                                                 extra_flags=self.extra_flags)
        deadline = time.perf_counter() + self.timeout
        while not app.server.get_clients():
            if not browser.alive():
                raise BrowserError(f"Chromium exited ({browser.proc.returncode}): "
                                   f"{browser.log_tail()}")
            if time.perf_counter() > deadline:
                raise BrowserError(f"the view did not load in Chromium within "
                                   f"{self.timeout:.0f} s: {browser.log_tail()}")
            time.sleep(0.05)
        self.client = next(iter(app.server.get_clients().values()))
        # The browser's first frame comes before its lights are set up (darker); render a
        # small throwaway frame so that every picture shows the final scene.
        self.capture(size=(64, 48))

    def show(self, view, select: int | None = 0) -> None:
        """Show ``view`` with grasp ``select`` selected (starts the browser on first use)."""
        if self.app is None:
            self._start(view, select)
        else:
            self.app.load(view, select)

    def capture(self, eye=None, look_at=None, size: tuple[int, int] | None = None
                ) -> np.ndarray:
        """The browser's rendering ``(H, W, 3)`` uint8 (transparent background -> white),
        from ``eye`` to ``look_at`` (default: the view's camera), ``size`` = (W, H) pixels
        (default: the renderer's)."""
        from reachgrasp.viewers.scene_view import CAMERA_FOV

        w, h = size or (self.width, self.height)
        if self.app is None:
            raise BrowserError("nothing shown yet")
        if eye is None or look_at is None:
            eye, look_at = self.app.current_view().camera(CAMERA_FOV)
        self.app.server.flush()
        time.sleep(0.3)  # let the scene updates reach the browser before the render request
        try:
            img = self.client.get_render(
                int(h), int(w), wxyz=camera_wxyz(eye, look_at),
                position=np.asarray(eye, float), fov=CAMERA_FOV, transport_format="png",
                timeout=self.timeout)
        except (RuntimeError, TimeoutError) as exc:
            raise BrowserError(f"Chromium did not render the view: {exc}") from None
        img = np.asarray(img)
        if img.ndim == 3 and img.shape[2] == 4:
            a = img[..., 3:4].astype(np.float32) / 255.0
            img = (img[..., :3] * a + 255.0 * (1.0 - a)).round().astype(np.uint8)
        return img

    def render(self, view, select: int | None, out_path: str | Path) -> Path:
        self.show(view, select)
        return write_png(self.capture(), out_path)

    def close(self) -> None:
        if self.browser is not None:
            self.browser.close()
            self.browser = None
        if self.app is not None:
            self.app.close()
            self.app = None

    def __enter__(self) -> SceneRenderer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def render_png(scene, grasps, select: int | None = 0, out_path: str | Path = "scene.png", *,
               execution=None, reach_map=None, object_spec: str | None = None,
               width: int = 1024, height: int = 768) -> Path:
    """Render ``scene`` with ``grasps`` to a PNG, grasp ``select`` selected, arm at its
    configuration.

    ``scene``: a Scene, a scene file or bundled name, or None (bare grasp list); ``grasps``:
    a grasps.json path, its mapping, a ``PlanResult`` or a
    :class:`~reachgrasp.viewers.records.GraspSet` (or None); ``execution``: a run.json path
    or mapping. Raises :class:`BrowserError` when Chromium is missing or fails.
    """
    from reachgrasp.viewers.records import GraspSet, read_execution, read_grasps
    from reachgrasp.viewers.scene_view import build_view

    if isinstance(scene, (str, Path)):
        from reachgrasp.workspace.scene import load_scene

        scene = load_scene(str(scene))
    gs = grasps if isinstance(grasps, GraspSet) or grasps is None else read_grasps(grasps)
    ex = None if execution is None else read_execution(execution)
    view = build_view(scene, gs, ex, reach_map=reach_map, object_spec=object_spec)
    if view.n_grasps == 0:
        select = None
    with SceneRenderer(width, height) as r:
        return r.render(view, select, out_path)
