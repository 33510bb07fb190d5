"""A floor map of where a mobile robot can stand to grasp the object (matplotlib, headless).

Per base cell of the region (world frame, m): the inverse-reachability score at the best
yaw (colour; grey where the footprint is not clear, white where nothing is reached), a tick
showing that yaw (the base's x axis), the table and obstacles as outlines of their
footprints, the object, the region, and the best distinct base poses (the robot's footprint
disc with its heading; the chosen one in red when given).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from reachgrasp.fileio import atomic_write
from reachgrasp.geometry.shapes import Box, Cylinder, Shape, Sphere
from reachgrasp.workspace.base_placement import BaseMap
from reachgrasp.workspace.scene import Scene

__all__ = ["plot_base_map"]


def _outline(s: Shape) -> np.ndarray:
    """The shape's footprint on the floor: a polygon ``(n, 2)`` (world frame, m)."""
    if isinstance(s, (Cylinder, Sphere)) and abs(s.pose[2, 2]) > 0.999:
        r = float(s.radius)
        a = np.linspace(0, 2 * np.pi, 48)
        return s.pose[:2, 3] + r * np.column_stack([np.cos(a), np.sin(a)])
    if isinstance(s, Box):
        h = 0.5 * np.asarray(s.size, float)
        c = np.array([[a, b, e] for a in (-h[0], h[0]) for b in (-h[1], h[1])
                      for e in (-h[2], h[2])]) @ s.pose[:3, :3].T + s.pose[:3, 3]
        from scipy.spatial import ConvexHull

        xy = c[:, :2]
        try:
            return xy[ConvexHull(xy).vertices]
        except Exception:  # degenerate (a flat box seen edge on): its bounding box
            pass
    lo, hi = s.bounds()[:, :2]
    return np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]])


def plot_base_map(scene: Scene, bm: BaseMap, path: str | Path, footprint: float,
                  poses: list[tuple[float, float, float]] | None = None,
                  chosen: tuple[float, float, float] | None = None, title: str = "") -> Path:
    """Write the floor map of ``bm`` (:func:`~reachgrasp.workspace.base_placement.base_map`
    of ``scene``) to ``path`` (PNG, SVG, PDF...); ``poses`` (x, y, yaw; m, rad) are drawn
    as footprint discs of radius ``footprint`` m, ``chosen`` in red."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Polygon, Rectangle

    best, yaw = bm.best_yaw()
    img = np.where(np.isfinite(best), best, np.nan)
    fig, ax = plt.subplots(figsize=(7.5, 6.5))
    dx = bm.xs[1] - bm.xs[0] if len(bm.xs) > 1 else 0.05
    dy = bm.ys[1] - bm.ys[0] if len(bm.ys) > 1 else 0.05
    ext = (bm.xs[0] - dx / 2, bm.xs[-1] + dx / 2, bm.ys[0] - dy / 2, bm.ys[-1] + dy / 2)
    blocked = np.where(~bm.free, 1.0, np.nan)
    ax.imshow(blocked.T, origin="lower", extent=ext, cmap="Greys", vmin=0, vmax=2.5,
              interpolation="nearest")
    shown = np.where(img > 0, img, np.nan)
    im = ax.imshow(shown.T, origin="lower", extent=ext, cmap="viridis",
                   interpolation="nearest")
    fig.colorbar(im, ax=ax, shrink=0.8,
                 label="reachability score at the best yaw (sum of SDF depth)")
    every = max(1, int(round(0.15 / max(dx, 1e-9))))
    I, J = np.meshgrid(np.arange(0, len(bm.xs), every), np.arange(0, len(bm.ys), every),
                       indexing="ij")
    m = np.isfinite(img[I, J]) & (img[I, J] > 0)
    if m.any():
        X, Y, A = bm.xs[I[m]], bm.ys[J[m]], yaw[I[m], J[m]]
        ax.quiver(X, Y, np.cos(A), np.sin(A), color="white", scale=40, width=0.0025,
                  headwidth=3, alpha=0.8)
    for s in scene.world_shapes():
        face = "#c8a165" if s is scene.table else "#8c8c8c"
        ax.add_patch(Polygon(_outline(s), closed=True, facecolor=face, edgecolor="k",
                             alpha=0.55 if s is scene.table else 0.8, lw=1.0))
    o = scene.object_pose[:2, 3]
    ax.plot(o[0], o[1], marker="*", color="red", ms=14, mec="k", label="object")
    if scene.base is not None:
        (x0, x1), (y0, y1) = scene.base.x, scene.base.y
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, ls="--", ec="k",
                               lw=1.0, label="base region"))
    for k, (x, y, a) in enumerate(poses or []):
        red = chosen is not None and np.allclose((x, y, a), chosen)
        col = "red" if red else "orange"
        ax.add_patch(Circle((x, y), footprint, fill=False, ec=col, lw=2 if red else 1.2))
        ax.arrow(x, y, footprint * np.cos(a), footprint * np.sin(a), color=col,
                 width=0.008, length_includes_head=True)
        ax.annotate(str(k + 1), (x, y), color=col, ha="center", va="center", fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlim(min(ext[0], o[0]) - 0.2, max(ext[1], o[0]) + 0.2)
    ax.set_ylim(min(ext[2], o[1]) - 0.2, max(ext[3], o[1]) + 0.2)
    ax.set_xlabel("world x (m)")
    ax.set_ylabel("world y (m)")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(title or f"{scene.name}: where the base can stand (ticks: best yaw; "
                 "grey: footprint blocked)", fontsize=9)
    fig.tight_layout()
    p = Path(path)
    fmt = p.suffix.lower().lstrip(".") or "png"
    with atomic_write(p, "wb", "picture") as fh:
        fig.savefig(fh, format=fmt, dpi=110)
    plt.close(fig)
    return p
