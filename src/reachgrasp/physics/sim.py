"""A compiled MuJoCo model with handles to the hand, its servos and the object, and the phases
of the lift protocol (close, squeeze, lift, hold) shared by the hand and arm tests.

World frame: the frame of the generated model (the object's world / robot base frame, z up,
gravity -z). The object's grip is measured as its centre of mass and orientation in the hand
root frame.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from reachgrasp.errors import ModelError
from reachgrasp.physics.hand_mjcf import HandHandles
from reachgrasp.physics.params import ContactModel, PhysicsParams
from reachgrasp.physics.results import PhaseInfo
from reachgrasp.transforms import rotation_angle

__all__ = ["Rig", "min_jerk", "GripState", "PhaseLog", "LiftOutcome", "close_and_lift", "clocks"]

CHECK_EVERY = 10  # steps between early-stop checks


def min_jerk(s: np.ndarray | float) -> np.ndarray | float:
    """Minimum-jerk profile on [0, 1]: 10 s^3 - 15 s^4 + 6 s^5 (clipped)."""
    s = np.clip(s, 0.0, 1.0)
    return s**3 * (10 - 15 * s + 6 * s * s)


def _rot_angle(Ra: np.ndarray, Rb: np.ndarray) -> float:
    return float(rotation_angle(Ra, Rb))


@dataclass(frozen=True)
class GripState:
    """Object centre of mass in the hand frame ``p_hand`` (3,), orientation in the hand frame
    ``R_hand`` (3, 3), and its world centre of mass ``p_world`` (3,)."""

    p_hand: np.ndarray
    R_hand: np.ndarray
    p_world: np.ndarray

    def shift(self, other: GripState) -> float:
        return float(np.linalg.norm(other.p_hand - self.p_hand))


class Rig:
    """A MuJoCo model built from MJCF text plus the names :mod:`hand_mjcf` generated."""

    def __init__(self, xml: str, hand, handles: HandHandles, params: PhysicsParams,
                 contact: ContactModel, object_mass: float):
        from reachgrasp.optional import require

        mujoco = require("mujoco", "the MuJoCo lift test")
        self.mj = mujoco
        try:
            self.model = mujoco.MjModel.from_xml_string(xml)
        except ValueError as exc:
            raise ModelError(f"MuJoCo rejected the generated model: "
                             f"{str(exc).splitlines()[0]}") from None
        self.data = mujoco.MjData(self.model)
        self.xml = xml
        self.hand = hand
        self.handles = handles
        self.params = params
        self.contact = contact
        self.object_mass = object_mass
        m = self.model
        name = mujoco.mj_name2id
        B, J, A = mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_ACTUATOR
        self.obj_body = name(m, B, "object")
        self.hand_body = name(m, B, handles.root)
        self.obj_qadr = int(m.jnt_qposadr[name(m, J, "object_free")])
        self.obj_dadr = int(m.jnt_dofadr[name(m, J, "object_free")])
        self.hand_qadr = np.array([m.jnt_qposadr[name(m, J, n)] for n in handles.joints])
        self.hand_act = np.array([name(m, A, n) for n in handles.actuators])
        jts = [hand.joints[j] for j in handles.actuator_joint]
        self.act_dof = np.array([jt.dof for jt in jts])
        self.act_ratio = np.array([jt.ratio for jt in jts])
        self.act_offset = np.array([jt.offset for jt in jts])
        self.act_lim = np.array([jt.limits for jt in jts]).reshape(-1, 2)
        link_of_body = {}
        for lk in hand.links:
            b = name(m, B, f"hand_{lk.name}")
            if b >= 0:
                link_of_body[b] = lk.name
        self.link_of_body = link_of_body
        self.closed = np.where(hand.dof_closing < 0, hand.dof_limits[:, 0],
                               hand.dof_limits[:, 1])

    # ------------------------------------------------------------------ state
    def hand_ctrl(self, dofs: np.ndarray) -> None:
        """Servo targets for DOF command ``dofs`` (coupling ratio * dof + offset, clamped)."""
        tgt = self.act_ratio * np.asarray(dofs)[self.act_dof] + self.act_offset
        self.data.ctrl[self.hand_act] = np.clip(tgt, self.act_lim[:, 0], self.act_lim[:, 1])

    def hold_posture(self, fraction: float) -> None:
        """Servo targets that hold the reached joint values with ``fraction`` of each servo's
        force limit in its closing direction (held DOFs keep their targets)."""
        m, d = self.model, self.data
        qadr = m.jnt_qposadr[m.actuator_trnid[self.hand_act, 0]]
        closing = self.hand.dof_closing[self.act_dof]
        sign = np.sign(self.act_ratio) * closing
        kp = m.actuator_gainprm[self.hand_act, 0]
        limit = m.actuator_forcerange[self.hand_act, 1]
        tgt = d.qpos[qadr] + sign * fraction * limit / kp
        tgt = np.clip(tgt, self.act_lim[:, 0], self.act_lim[:, 1])
        d.ctrl[self.hand_act] = np.where(closing != 0, tgt, d.ctrl[self.hand_act])

    def set_hand_joints(self, dofs: np.ndarray) -> None:
        q = self.hand.joint_values(dofs)
        self.data.qpos[self.hand_qadr] = q[list(self.handles.joint_index)]

    def set_object_pose(self, T: np.ndarray) -> None:
        from reachgrasp.transforms import matrix_to_quat

        x, y, z, w = matrix_to_quat(T[:3, :3])
        self.data.qpos[self.obj_qadr:self.obj_qadr + 7] = [*T[:3, 3], w, x, y, z]
        self.data.qvel[self.obj_dadr:self.obj_dadr + 6] = 0.0

    def hand_pose(self) -> np.ndarray:
        T = np.eye(4)
        T[:3, :3] = self.data.xmat[self.hand_body].reshape(3, 3)
        T[:3, 3] = self.data.xpos[self.hand_body]
        return T

    def grip(self) -> GripState:
        T = self.hand_pose()
        Rh = T[:3, :3]
        p = self.data.xipos[self.obj_body].copy()
        Ro = self.data.ximat[self.obj_body].reshape(3, 3)
        return GripState(Rh.T @ (p - T[:3, 3]), Rh.T @ Ro, p)

    def links_in_contact(self) -> tuple[str, ...]:
        d, m = self.data, self.model
        n = d.ncon
        if n == 0:
            return ()
        g = np.asarray(d.contact.geom[:n])
        b = m.geom_bodyid[g]
        out = set()
        for b1, b2 in b:
            if b1 == self.obj_body and b2 in self.link_of_body:
                out.add(self.link_of_body[b2])
            elif b2 == self.obj_body and b1 in self.link_of_body:
                out.add(self.link_of_body[b1])
        return tuple(sorted(out))

    def unstable(self) -> bool:
        w = self.data.warning
        bad = self.mj.mjtWarning
        return bool(w[bad.mjWARN_BADQACC].number or w[bad.mjWARN_BADQPOS].number
                    or w[bad.mjWARN_BADQVEL].number)

    def set_object_floating(self, floating: bool) -> None:
        self.model.body_gravcomp[self.obj_body] = 1.0 if floating else 0.0

    # ------------------------------------------------------------------ stepping
    def steps(self, seconds: float) -> int:
        return max(1, int(round(seconds / self.model.opt.timestep)))

    def run(self, seconds: float, control: Callable[[float], None] | None = None,
            stop: Callable[[], bool] | None = None) -> bool:
        """Step ``seconds``; ``control(s)`` (s = phase fraction in (0, 1]) before each step;
        ``stop()`` every few steps ends early. Returns True when stopped early."""
        n = self.steps(seconds)
        m, d, step = self.model, self.data, self.mj.mj_step
        if control is None:
            done = 0
            while done < n:
                k = n - done if stop is None else min(CHECK_EVERY, n - done)
                step(m, d, k)
                done += k
                if stop is not None and stop():
                    return True
            return False
        for i in range(n):
            if control is not None:
                control((i + 1) / n)
            step(m, d)
            if stop is not None and (i + 1) % CHECK_EVERY == 0 and stop():
                return True
        return False


class PhaseLog:
    """Collects :class:`PhaseInfo` records as the protocol runs."""

    def __init__(self, rig: Rig):
        self.rig = rig
        self.phases: list[PhaseInfo] = []
        self._start = rig.grip()
        self._t = rig.data.time

    def mark(self) -> None:
        """Restart the current phase here (after the hand was placed), recording nothing."""
        self._start, self._t = self.rig.grip(), self.rig.data.time

    def end(self, name: str) -> None:
        g = self.rig.grip()
        s = self._start
        self.phases.append(PhaseInfo(
            name=name, seconds=float(self.rig.data.time - self._t),
            object_shift_m=s.shift(g),
            object_world_shift_m=float(np.linalg.norm(g.p_world - s.p_world)),
            object_rotation_rad=_rot_angle(s.R_hand, g.R_hand),
            hand_links_in_contact=self.rig.links_in_contact()))
        self._start, self._t = g, self.rig.data.time


@dataclass(frozen=True)
class LiftOutcome:
    """Grip change from the start of the lift to the end: ``drop`` (m, object centre of mass
    in the hand frame), ``rotation`` (rad, in the hand frame), ``lift`` (m, world z rise of
    the object), ``early_stop`` (stopped once the object was clearly lost)."""

    drop: float
    rotation: float
    lift: float
    early_stop: bool


def close_and_lift(rig: Rig, log: PhaseLog, start_dofs: np.ndarray,
                   lift: Callable[[float], None]) -> LiftOutcome:
    """Close (command ramp to the closed limits), squeeze, lift (``lift(s)`` with the
    minimum-jerk fraction s of the height) and hold."""
    p = rig.params.protocol
    start = np.asarray(start_dofs, float)
    moving = rig.hand.dof_closing != 0
    target = np.where(moving, rig.closed, start)

    def ramp(s):
        rig.hand_ctrl(start + (target - start) * s)

    rig.run(p.close_s, ramp)
    log.end("close")
    rig.run(p.squeeze_s)
    hold = rig.params.hand.for_hand(rig.hand.name).hold_fraction
    if hold > 0:
        rig.hold_posture(hold)
    log.end("squeeze")
    rig.set_object_floating(False)
    g0 = rig.grip()

    def slipped() -> bool:
        return g0.shift(rig.grip()) > p.early_stop_m or rig.unstable()

    stopped = rig.run(p.lift_s, lambda s: lift(float(min_jerk(s))), slipped)
    log.end("lift")
    if not stopped and p.hold_s > 0:
        stopped = rig.run(p.hold_s, None, slipped)
        log.end("hold")
    g1 = rig.grip()
    return LiftOutcome(g0.shift(g1), _rot_angle(g0.R_hand, g1.R_hand),
                       float(g1.p_world[2] - g0.p_world[2]), bool(stopped))


def clocks() -> tuple[float, float]:
    """(wall, process CPU) seconds."""
    return time.perf_counter(), time.process_time()
