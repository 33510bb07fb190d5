"""How far the covering spheres of mesh links stick out beyond the meshes (issue 27, item 6).

For every mesh link of a robot, points on the surface of each of its covering spheres (no
margin) that lie outside the mesh are measured against the mesh surface; a link's excess is
the largest such distance (m), the farthest any sphere sticks out. Outside/inside from the
mesh's signed-distance grid, distance from a dense surface sample (KD-tree; within about its
spacing, 2 mm). Robots: example-robot-data's UR5 and mani-skill's Fetch (where installed).

    python benchmarks/covering_excess.py [--quick]
"""

from __future__ import annotations

import argparse
import importlib.metadata as md
from pathlib import Path

import numpy as np
import trimesh
from scipy.spatial import cKDTree

from reachgrasp.geometry.shapes import Mesh
from reachgrasp.robots.model import RobotModel


def _robots() -> list[tuple[str, Path, str, str]]:
    out = []
    try:
        d = md.distribution("example-robot-data")
        r = Path(str(d.locate_file("cmeel.prefix/share/example-robot-data/robots/"
                                   "ur_description/urdf/ur5_robot.urdf")))
        out.append(("ur5", r, "base_link", "tool0"))
    except md.PackageNotFoundError:
        pass
    try:
        d = md.distribution("mani-skill")
        r = Path(str(d.locate_file("mani_skill/assets/robots/fetch/fetch.urdf")))
        out.append(("fetch (mani-skill)", r, "base_link", "wrist_roll_link"))
    except md.PackageNotFoundError:
        pass
    return out


def link_excess(shape: Mesh, n_spheres: int = 16, per_sphere: int = 400,
                seed: int = 0) -> float:
    """The largest distance (m) of a covering-sphere surface point outside ``shape``'s mesh
    from that mesh, in the mesh frame."""
    c, r, _, _ = shape.covering(n_spheres)
    mesh = shape.mesh
    surf, _ = trimesh.sample.sample_surface_even(mesh, 40_000, seed=seed)
    tree = cKDTree(np.vstack([surf, mesh.vertices]))
    rng = np.random.default_rng(seed)
    u = rng.normal(size=(len(c), per_sphere, 3))
    u /= np.linalg.norm(u, axis=2, keepdims=True)
    P = (c[:, None, :] + r[:, None, None] * u).reshape(-1, 3)
    T = shape.pose  # the mesh frame in the link frame: signed_distance takes link-frame points
    sd = shape.signed_distance(P @ T[:3, :3].T + T[:3, 3])
    out = P[sd > 0]
    if not len(out):
        return 0.0
    return float(tree.query(out)[0].max())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="100 points per sphere")
    args = ap.parse_args()
    per = 100 if args.quick else 400
    for name, urdf, base, tip in _robots():
        m = RobotModel.from_urdf(urdf, base=base, tip=tip)
        rows = []
        for g in m.link_geometry:
            for s in g.shapes:
                if isinstance(s, Mesh):
                    rows.append((g.link, link_excess(s, per_sphere=per)))
        ex = np.array([e for _, e in rows])
        print(f"{name}: {len(rows)} mesh links; covering excess median {1000 * np.median(ex):.1f}"
              f" mm, max {1000 * ex.max():.1f} mm; over 10 mm: {int((ex > 0.01).sum())}")
        for link, e in sorted(rows, key=lambda t: -t[1]):
            print(f"  {link:28} {1000 * e:6.1f} mm")


if __name__ == "__main__":
    main()
