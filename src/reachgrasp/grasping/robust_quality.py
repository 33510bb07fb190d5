"""Robust grasp quality: the expected epsilon and the probability of force closure of a grasp
under sampled uncertainty (Dex-Net's robust Ferrari-Canny), with the margins of a parallel
gripper.

Per sample, the object is moved by a small rigid perturbation about its centre of mass
(rotation vector and translation, each component Gaussian: ``sigma_rotation_rad``,
``sigma_position_m``), the friction is drawn from ``N(friction, friction_sigma)`` (at least
:data:`MIN_FRICTION`), and the hand, placed at the grasp's pose with its starting DOFs (the
pre-grasp DOFs, where the lift test and execution start closing), is **closed again** by
:func:`~reachgrasp.grasping.autograsp.autograsp` against the moved object: the contacts are
those the closing reaches, not the nominal contacts moved. A hand whose start posture lies in
the moved object backs off along its approach direction (:data:`BACK_OFF_STEP` steps, up to
:data:`BACK_OFF_MAX`) as an approach that stops at contact would; one still inside counts as
a failed sample. The wrench space is that of :mod:`reachgrasp.grasping.quality`: point
contacts with friction, or soft fingers (``contact="soft"``: torsional friction over a patch of
``patch_radius_m``). Obstacles are left out of the closing (the object moves, the hand and the
scene do not; :attr:`PlannerConfig.clear_fingers` already rejects fingers on obstacles).

The samples are common random numbers: one seeded draw serves every grasp of a call, so two
grasps are compared under the same perturbations and a run is deterministic.

Margins of a parallel gripper (a hand with a centring DOF): the opening after closing, as a
fraction ``u`` of the DOF's range, is penalised near both ends by ``min(1, min(u, 1 - u) /
opening_margin)``. A start posture that penetrates the object's distance field by more than
:data:`PENETRATION_TOL` is penalised by ``max(0, 1 - depth / penetration_scale_m)``. The
**score** is the expected epsilon times both factors; grasps are ranked by it.

Frames: grasp poses in the object frame (4x4, m); epsilon unitless as in
:mod:`~reachgrasp.grasping.quality`.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass

import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.grasping.autograsp import autograsp
from reachgrasp.grasping.contacts import Contact
from reachgrasp.grasping.limits import ROBUST_SAMPLES, check_int
from reachgrasp.grasping.quality import (
    NOT_FORCE_CLOSURE,
    contact_wrenches,
    soft_finger_wrenches,
    wrench_epsilon,
)
from reachgrasp.grasping.world import CollisionWorld, hand_link_poses, is_legal
from reachgrasp.transforms import axis_angle_to_matrix

__all__ = ["RobustConfig", "RobustQuality", "Perturbations", "robust_quality",
           "robust_qualities", "opening_fraction", "start_penetration", "CONTACT_MODELS",
           "MIN_FRICTION"]

CONTACT_MODELS = ("soft", "point")
MIN_FRICTION = 0.05        # a sampled friction below this is raised to it
BACK_OFF_STEP = 0.002      # m
BACK_OFF_MAX = 0.006       # m
PENETRATION_TOL = 0.001    # m of start penetration left unpenalised (grid interpolation)


@dataclass(frozen=True)
class RobustConfig:
    """Settings of the robust quality (see the module docstring). ``samples``: perturbed
    closings per grasp; ``sigma_position_m`` (m) / ``sigma_rotation_rad`` (rad): standard
    deviation of each component of the object's translation / rotation vector;
    ``friction`` / ``friction_sigma``: mean and standard deviation of the sampled friction
    (``friction`` None: each contact's own, the material table's); ``contact``: ``"soft"``
    (soft finger) or ``"point"`` (point contact with friction); ``patch_radius_m``: the
    soft finger's patch radius (m); ``opening_margin``: fraction of a centring DOF's range
    penalised at each end (0: none); ``penetration_scale_m``: start penetration (m) that
    zeroes the score; ``seed``: the perturbations' seed; ``threads``: grasps scored in
    parallel (None: up to 2)."""

    samples: int = 8
    sigma_position_m: float = 0.003
    sigma_rotation_rad: float = math.radians(3.0)
    friction: float | None = 0.5
    friction_sigma: float = 0.1
    contact: str = "soft"
    patch_radius_m: float = 0.01
    n_edges: int = 8
    opening_margin: float = 0.15
    penetration_scale_m: float = 0.005
    seed: int = 0
    threads: int | None = None

    def __post_init__(self) -> None:
        lo, hi = ROBUST_SAMPLES
        if isinstance(self.samples, bool) or not isinstance(self.samples, int) or not (
                lo <= self.samples <= hi):
            raise InputError(f"robust samples must be an integer in {lo} .. {hi:,}, got "
                             f"{self.samples!r}")
        check_int("seed", self.seed, "robust seed")
        check_int("n_edges", self.n_edges, "robust n_edges")
        for name in ("sigma_position_m", "sigma_rotation_rad", "friction_sigma",
                     "patch_radius_m", "opening_margin"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise InputError(f"robust {name} must be a finite number >= 0, got {v!r}")
        if self.friction is not None and not (
                isinstance(self.friction, (int, float)) and math.isfinite(self.friction)
                and self.friction > 0):
            raise InputError(f"robust friction must be a positive number, got "
                             f"{self.friction!r}")
        if not (math.isfinite(self.penetration_scale_m) and self.penetration_scale_m > 0):
            raise InputError("robust penetration_scale_m must be positive")
        if self.opening_margin >= 0.5:
            raise InputError(f"robust opening_margin must be below 0.5 (a fraction of the "
                             f"range at each end), got {self.opening_margin}")
        if self.contact not in CONTACT_MODELS:
            raise InputError(f"unknown contact model '{self.contact}' "
                             f"({', '.join(CONTACT_MODELS)})")

    @property
    def noiseless(self) -> bool:
        """No pose noise: every sample closes at the nominal pose."""
        return self.sigma_position_m == 0 and self.sigma_rotation_rad == 0

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class RobustQuality:
    """The robust quality of one grasp: ``expected_epsilon`` (mean over samples of the
    epsilon, a sample out of force closure counting 0), ``force_closure_probability``
    (fraction of samples in force closure), ``nominal_epsilon`` (closed again at the
    nominal pose, at the mean friction), ``opening`` (fraction of the centring DOF's range
    after closing at the nominal pose; None without one), ``margin`` (the product of the
    opening and penetration factors, in [0, 1]), ``start_penetration_m`` (m, >= 0),
    ``score`` (``expected_epsilon * margin``) and the ``samples`` drawn."""

    expected_epsilon: float
    force_closure_probability: float
    nominal_epsilon: float
    opening: float | None
    margin: float
    start_penetration_m: float
    score: float
    samples: int

    def to_dict(self) -> dict:
        return {"score": float(self.score), "expected_epsilon": float(self.expected_epsilon),
                "force_closure_probability": float(self.force_closure_probability),
                "nominal_epsilon": float(self.nominal_epsilon),
                "opening": None if self.opening is None else float(self.opening),
                "margin": float(self.margin),
                "start_penetration_m": float(self.start_penetration_m),
                "samples": int(self.samples)}


@dataclass(frozen=True)
class Perturbations:
    """Seeded samples shared by every grasp of a call: object motions ``deltas (n, 4, 4)``
    (object frame, about the centre of mass) and frictions ``mu (n,)``."""

    deltas: np.ndarray
    mu: np.ndarray

    @classmethod
    def draw(cls, cfg: RobustConfig, center_of_mass: np.ndarray) -> Perturbations:
        rng = np.random.default_rng(cfg.seed)
        n = cfg.samples
        rot = rng.normal(0.0, 1.0, (n, 3)) * cfg.sigma_rotation_rad
        trans = rng.normal(0.0, 1.0, (n, 3)) * cfg.sigma_position_m
        mu_noise = rng.normal(0.0, 1.0, n) * cfg.friction_sigma
        c = np.asarray(center_of_mass, dtype=float)
        D = np.tile(np.eye(4), (n, 1, 1))
        ang = np.linalg.norm(rot, axis=1)
        axis = np.where(ang[:, None] > 0, rot / np.maximum(ang, 1e-300)[:, None],
                        np.array([0.0, 0.0, 1.0]))
        R = axis_angle_to_matrix(axis, ang).reshape(n, 3, 3)
        D[:, :3, :3] = R
        D[:, :3, 3] = c - R @ c + trans  # x -> R (x - c) + c + t
        return cls(D, mu_noise)

    def friction(self, cfg: RobustConfig, own: np.ndarray) -> np.ndarray:
        """Per sample and contact ``(n, nc)``: the sampled friction (the contacts' ``own``
        plus the noise when ``cfg.friction`` is None)."""
        base = (np.asarray(own, dtype=float)[None, :] if cfg.friction is None
                else np.full((1, len(own)), float(cfg.friction)))
        return np.maximum(base + self.mu[:, None], MIN_FRICTION)


def opening_fraction(hand, dofs: np.ndarray) -> float | None:
    """Fraction of its range the first centring DOF is open at ``dofs`` (0 closed, 1 fully
    open), None for a hand without one."""
    if not hand.centring:
        return None
    i = hand.centring[0].dof
    lo, hi = hand.dof_limits[i]
    frac = (float(dofs[i]) - lo) / max(hi - lo, 1e-12)
    return frac if hand.dof_closing[i] < 0 else 1.0 - frac


def start_penetration(hand, obj, T_hand: np.ndarray, q: np.ndarray) -> float:
    """Depth (m, >= 0) of the deepest hand surface sample inside the object's distance field,
    the hand at ``T_hand`` (object frame) with joint values ``q``."""
    poses = hand_link_poses(hand, T_hand, q)
    deepest = 0.0
    for li, lk in enumerate(hand.links):
        if len(lk.points) == 0:
            continue
        P = lk.points @ poses[li, :3, :3].T + poses[li, :3, 3]
        deepest = min(deepest, float(obj.distance_grid.signed_distance(P).min()))
    return -deepest


def _epsilon(contacts: list[Contact], mu: np.ndarray, obj, cfg: RobustConfig) -> float:
    if len(contacts) < 2:
        return NOT_FORCE_CLOSURE
    p = np.array([c.point for c in contacts])
    n = np.array([c.normal for c in contacts])
    if cfg.contact == "soft":
        w = soft_finger_wrenches(p, n, mu, obj.center_of_mass, obj.max_radius,
                                 cfg.patch_radius_m, cfg.n_edges)
    else:
        w = contact_wrenches(p, n, mu, obj.center_of_mass, obj.max_radius, cfg.n_edges)
    return float(wrench_epsilon(w, volume=False).epsilon)


def _close(hand, world, T: np.ndarray, dofs: np.ndarray, q0: np.ndarray,
           points_per_link: int) -> list[Contact] | None:
    """Contacts after closing from ``T`` (backing off when the start collides); None when
    the start stays inside the object."""
    if not is_legal(hand, world, T, q0):
        d = T[:3, :3] @ hand.approach[:3, 2]
        for k in range(1, int(round(BACK_OFF_MAX / BACK_OFF_STEP)) + 1):
            Tb = T.copy()
            Tb[:3, 3] -= d * (k * BACK_OFF_STEP)
            if is_legal(hand, world, Tb, q0):
                T = Tb
                break
        else:
            return None
    return autograsp(hand, world, T, dofs, max_points_per_link=points_per_link).contacts


def _one(hand, obj, world, pose: np.ndarray, dofs: np.ndarray, cfg: RobustConfig,
         pert: Perturbations, points_per_link: int) -> RobustQuality:
    pose = np.asarray(pose, dtype=float)
    dofs = np.clip(np.asarray(dofs, dtype=float), hand.dof_limits[:, 0], hand.dof_limits[:, 1])
    q0 = hand.joint_values(dofs)
    nominal = autograsp(hand, world, pose, dofs, max_points_per_link=points_per_link)
    own = np.array([c.mu for c in nominal.contacts])
    mean_mu = (own if cfg.friction is None
               else np.full(len(nominal.contacts), float(cfg.friction)))
    eps_nom = _epsilon(nominal.contacts, mean_mu, obj, cfg)
    eps = np.empty(cfg.samples)
    if cfg.noiseless:
        mu = pert.friction(cfg, own)
        for s in range(cfg.samples):
            eps[s] = _epsilon(nominal.contacts, mu[s], obj, cfg)
    else:
        for s in range(cfg.samples):
            # the hand relative to the moved object: inv(delta) @ pose
            D = pert.deltas[s]
            Di = np.eye(4)
            Di[:3, :3] = D[:3, :3].T
            Di[:3, 3] = -D[:3, :3].T @ D[:3, 3]
            contacts = _close(hand, world, Di @ pose, dofs, q0, points_per_link)
            if contacts is None:
                eps[s] = NOT_FORCE_CLOSURE
                continue
            own_s = np.array([c.mu for c in contacts])
            eps[s] = _epsilon(contacts, pert.friction(cfg, own_s)[s], obj, cfg)
    fc = eps > 0
    expected = float(np.where(fc, eps, 0.0).mean())
    opening = opening_fraction(hand, nominal.dofs)
    m_open = 1.0
    if opening is not None and cfg.opening_margin > 0:
        m_open = min(1.0, max(0.0, min(opening, 1.0 - opening)) / cfg.opening_margin)
    pen = start_penetration(hand, obj, pose, q0)
    m_pen = max(0.0, 1.0 - max(pen - PENETRATION_TOL, 0.0) / cfg.penetration_scale_m)
    margin = m_open * m_pen
    return RobustQuality(expected, float(fc.mean()), eps_nom, opening, margin, pen,
                         expected * margin, cfg.samples)


def robust_qualities(hand, obj, poses: Sequence[np.ndarray], dofs: Sequence[np.ndarray],
                     config: RobustConfig | None = None,
                     points_per_link: int = 2) -> list[RobustQuality]:
    """The robust quality of each grasp: hand root ``poses`` (4x4, object frame) with the
    starting ``dofs`` of its closing (the pre-grasp DOFs), all under the same seeded
    perturbations (see the module docstring)."""
    cfg = config or RobustConfig()
    if len(poses) != len(dofs):
        raise InputError(f"{len(poses)} grasp poses but {len(dofs)} DOF vectors")
    if not poses:
        return []
    world = CollisionWorld(obj, [])
    pert = Perturbations.draw(cfg, obj.center_of_mass)
    workers = max(1, cfg.threads or min(2, os.cpu_count() or 1))

    def score(i: int) -> RobustQuality:
        return _one(hand, obj, world, poses[i], dofs[i], cfg, pert, points_per_link)

    if workers > 1 and len(poses) > 1:
        with ThreadPoolExecutor(workers) as ex:
            return list(ex.map(score, range(len(poses))))
    return [score(i) for i in range(len(poses))]


def robust_quality(hand, obj, pose: np.ndarray, dofs: np.ndarray,
                   config: RobustConfig | None = None,
                   points_per_link: int = 2) -> RobustQuality:
    """The robust quality of one grasp (see :func:`robust_qualities`)."""
    return robust_qualities(hand, obj, [pose], [dofs], config, points_per_link)[0]
