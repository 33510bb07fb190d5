"""Cross-section figure of a reachability map (like Fig. 1 of the paper).

At the grid height nearest ``z`` (metres, robot frame ``spec.frame``), the figure shows

* a heat map over x-y of the SDF reduced over all orientations at that cell (``reduce``:
  ``"max"`` = the best orientation, default, or ``"mean"``), in SDF units (grid cells), with
  the zero contour (the reachability boundary) drawn in black;
* at every ``arrow_stride``-th x-y cell (default: about 12 cells along the longer side) one
  arrow per yaw cell, for the grid orientation nearest the given
  ``roll`` and ``pitch`` (default 0, 0: horizontal approaches): the arrow is the hand's
  approach direction (x axis of the reachability link, projected onto x-y), green if that
  pose is reachable, red if not;
* dashed outlines where embedded obstacles (``build["embedded_obstacles"]``) cut the slice.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from reachgrasp.errors import InputError

__all__ = ["plot_slice"]


def _draw_obstacles(axp, rmap, zc, xs, ys, dx, dy) -> None:
    """Dashed outlines of embedded obstacles (``build["embedded_obstacles"]``) at height zc."""
    from reachgrasp.errors import ReachgraspError
    from reachgrasp.geometry.shapes import shape_from_dict

    recs = rmap.build.get("embedded_obstacles", [])
    dicts = [d for rec in recs for d in rec.get("obstacles", [])]
    if not dicts:
        return
    gx = np.linspace(xs[0] - dx / 2, xs[-1] + dx / 2, 4 * len(xs) + 1)
    gy = np.linspace(ys[0] - dy / 2, ys[-1] + dy / 2, 4 * len(ys) + 1)
    GX, GY = np.meshgrid(gx, gy, indexing="ij")
    pts = np.stack([GX, GY, np.full_like(GX, zc)], axis=-1)
    labelled = False
    for d in dicts:
        try:
            sd = shape_from_dict(d).signed_distance(pts)
        except ReachgraspError:  # e.g. a mesh file that is no longer there
            continue
        if sd.min() < 0 < sd.max():
            axp.contour(gy, gx, sd, levels=[0.0], colors="0.25", linestyles="--",
                        linewidths=1.5)
            if not labelled:
                axp.plot([], [], "--", color="0.25", label="embedded obstacle at this z")
                labelled = True


def plot_slice(rmap, z: float, out: str | Path, reduce: str = "max", roll: float = 0.0,
               pitch: float = 0.0, arrow_stride: int | None = None, dpi: int = 120) -> Path:
    """Write the cross-section at height ``z`` to the PNG ``out``; returns the path."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    from matplotlib.colors import TwoSlopeNorm

    from reachgrasp.transforms import rpy_to_matrix

    if reduce not in ("max", "mean"):
        raise InputError(f"reduce must be 'max' or 'mean', got {reduce!r}")
    spec = rmap.spec
    if not np.isfinite(z):
        raise InputError("z must be a finite number")
    if rmap.sdf is None:
        rmap = rmap.with_sdf()
    ax_vals = spec.axes()
    iz = int(np.argmin(np.abs(ax_vals[2] - z)))
    if abs(ax_vals[2][iz] - z) > spec.z_step:
        raise InputError(f"z = {z} m is outside the grid ({spec.z_min} .. {spec.z_max} m)")
    zc = float(ax_vals[2][iz])
    sl = rmap.sdf[:, :, iz]  # (nx, ny, nr, np, nw)
    flat = sl.reshape(sl.shape[0], sl.shape[1], -1)
    heat = flat.max(axis=2) if reduce == "max" else flat.mean(axis=2)

    def wrap_index(k, a):
        d = np.angle(np.exp(1j * (ax_vals[k] - a)))
        return int(np.argmin(np.abs(d)))

    ir, ip = wrap_index(3, roll), wrap_index(4, pitch)
    reach = rmap.reachable[:, :, iz, ir, ip, :]  # (nx, ny, nw)
    yaws = ax_vals[5]
    rpy = np.stack([np.full_like(yaws, ax_vals[3][ir]), np.full_like(yaws, ax_vals[4][ip]),
                    yaws], axis=-1)
    approach = rpy_to_matrix(rpy)[:, :, 0]  # hand x axis per yaw, (nw, 3)

    xs, ys = ax_vals[0], ax_vals[1]
    dx, dy = spec.x_step, spec.y_step
    ext_x, ext_y = xs[-1] - xs[0] + dx, ys[-1] - ys[0] + dy
    fig, axp = plt.subplots(figsize=(12.0, float(np.clip(10.0 * ext_x / ext_y, 4.0, 14.0)) + 1.6))
    lim = float(max(np.abs(heat).max(), 1e-6))
    norm = TwoSlopeNorm(vmin=-lim, vcenter=0.0, vmax=lim)
    # image in (y across, x up) like the paper: x forward is up, y left is left
    im = axp.imshow(heat, origin="lower", cmap="RdBu", norm=norm, aspect="equal",
                    extent=(ys[0] - dy / 2, ys[-1] + dy / 2, xs[0] - dx / 2, xs[-1] + dx / 2))
    if heat.min() < 0 < heat.max():
        axp.contour(ys, xs, heat, levels=[0.0], colors="k", linewidths=1.2)
    if arrow_stride is None:
        arrow_stride = max(1, int(round(max(len(xs), len(ys)) / 12)))
    st = int(arrow_stride)
    if st < 1:
        raise InputError("arrow_stride must be >= 1")
    xs_a, ys_a = xs[::st], ys[::st]
    reach = reach[::st, ::st]
    X, Y = np.meshgrid(xs_a, ys_a, indexing="ij")
    L = 0.45 * st * min(dx, dy)
    for k in range(len(yaws)):
        a = approach[k]
        n = np.hypot(a[0], a[1])
        if n < 1e-6:  # approach straight up/down: draw a dot instead of an arrow
            ok = reach[:, :, k]
            axp.scatter(Y[ok], X[ok], s=6, c="tab:green")
            axp.scatter(Y[~ok], X[~ok], s=6, c="tab:red")
            continue
        u, v = a[1] / n * L * n, a[0] / n * L * n  # plot axes are (y, x)
        for ok, col in ((reach[:, :, k], "#1a9e3f"), (~reach[:, :, k], "#d62728")):
            if np.any(ok):
                axp.quiver(Y[ok], X[ok], np.full(ok.sum(), u), np.full(ok.sum(), v),
                           color=col, angles="xy", scale_units="xy", scale=1.0,
                           width=0.0022, headwidth=4.0, headlength=4.5, alpha=0.95)
    _draw_obstacles(axp, rmap, zc, xs, ys, dx, dy)
    axp.plot([0.0], [0.0], marker="*", ms=14, color="k", label=f"{spec.frame} origin")
    axp.set_xlabel("y (m)")
    axp.set_ylabel("x (m)")
    axp.invert_xaxis()  # +y to the left, as seen from above looking forward along +x
    axp.set_title(f"{rmap.robot or 'robot'}: slice z = {zc:.2f} m; heat = SDF {reduce} over "
                  f"orientations (grid cells), black = boundary\narrows: approach direction "
                  f"(hand x) for roll {ax_vals[3][ir]:.2f}, pitch {ax_vals[4][ip]:.2f} rad, "
                  f"every yaw; green reachable, red unreachable", fontsize=10)
    fig.colorbar(im, ax=axp, shrink=0.9, pad=0.02, label="signed distance (grid cells)")
    axp.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    out = Path(out)
    fig.savefig(out, dpi=dpi)
    plt.close(fig)
    return out
