"""Level (b), full execution (the paper's Fig. 2 step 5): the arm follows a joint-space path to
the grasp under position control, the hand closes, the arm lifts the object and holds it.

Frames: the robot base frame is the world (z up). The path is a list of configurations in
``RobotModel.joint_names`` order from the start to the grasp. An object on a support first
rests alone (``protocol.rest_s``, the arm at the start); the path is then timed so that no
joint moves faster than ``params.arm.max_joint_speed`` (linear between waypoints) and held
for ``arm.settle_s``. The lift raises the hand root ``protocol.lift_height_m`` straight up
with its orientation held, through ``arm.lift_waypoints`` configurations from damped
least-squares differential IK on the simulated model, timed by the minimum-jerk profile.
Closing, squeeze, hold and the success test are those of :mod:`reachgrasp.physics.lift`.

    ex = ArmExecution.from_scene(load_scene("fetch/mustard_0"))
    result = ex.run(path, grasp)
"""

from __future__ import annotations

import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.geometry.shapes import Shape
from reachgrasp.physics.arm_mjcf import add_arm
from reachgrasp.physics.decomposition import convex_parts
from reachgrasp.physics.hand_mjcf import handles
from reachgrasp.physics.inputs import finite_array, grasp_spec, joint_path, resolve
from reachgrasp.physics.lift import is_supported
from reachgrasp.physics.mjcf import MJCF
from reachgrasp.physics.params import ContactModel, PhysicsParams, load_params
from reachgrasp.physics.results import LiftResult
from reachgrasp.physics.sim import PhaseLog, Rig, clocks, close_and_lift
from reachgrasp.transforms import check_finite, rotation_angle

__all__ = ["ArmExecution", "time_path"]

MAX_STEP = 0.05  # rad (m): largest joint change of one differential IK iteration


def time_path(path: np.ndarray, max_speed: float, dt: float) -> np.ndarray:
    """Arrival times (s) of the waypoints ``(n, dof)``: each segment takes the time its
    largest joint change needs at ``max_speed`` (at least one step ``dt``)."""
    seg = np.abs(np.diff(path, axis=0)).max(axis=1, initial=0.0) / max_speed
    return np.concatenate([[0.0], np.cumsum(np.maximum(seg, dt))])


def _dls_step(q, J, e, lo, hi, damping):
    """One damped least-squares step ``J dq = e`` (at most MAX_STEP per joint); joints that
    would pass a limit ``lo``/``hi`` are held at it and the step is solved again without them."""
    free = np.ones(len(q), dtype=bool)
    for _ in range(len(q)):
        Jf = J[:, free]
        dq = np.zeros(len(q))
        dq[free] = Jf.T @ np.linalg.solve(Jf @ Jf.T + damping**2 * np.eye(6), e)
        big = np.abs(dq).max()
        if big > MAX_STEP:
            dq *= MAX_STEP / big
        qn = q + dq
        out = free & ((qn < lo) | (qn > hi))
        if not out.any():
            return qn
        free &= ~out
        q = np.where(out, np.clip(qn, lo, hi), q)
        if not free.any():
            break
    return np.clip(q, lo, hi)


def _rot_log(R: np.ndarray) -> np.ndarray:
    """Rotation vector (3,) of a rotation matrix."""
    angle = np.arccos(np.clip((np.trace(R) - 1) / 2, -1.0, 1.0))
    if angle < 1e-9:
        return np.zeros(3)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return w * angle / (2 * np.sin(angle)) if angle < np.pi - 1e-6 else \
        angle * np.sqrt(np.maximum((np.diag(R) + 1) / 2, 0.0))


class ArmExecution:
    """A compiled robot + hand + object model for one contact model; :meth:`run` executes a
    path and a grasp.

    ``robot``: a bundled robot name or :class:`~reachgrasp.robots.registry.Robot`;
    ``hand_link``: the robot link the hand is mounted on (``hand_mount``, 4x4: the hand root
    in that link's frame, default identity); ``object_pose``:
    object frame in the robot base frame (4x4); ``static``: fixed shapes in the base frame
    (default: the robot's fixtures).
    """

    def __init__(self, robot, hand, obj, object_pose: np.ndarray, hand_link: str,
                 static: list[Shape] | None = None, contact: ContactModel | None = None,
                 params: PhysicsParams | None = None, hand_mount: np.ndarray | None = None):
        from reachgrasp.robots.registry import load_robot

        self.params = params or load_params()
        self.contact = contact or self.params.default_contact()
        self.robot = load_robot(robot) if isinstance(robot, str) else robot
        self.hand, self.obj = resolve(hand, obj)
        self.object_pose = check_finite("object pose", object_pose)
        if self.object_pose.shape != (4, 4):
            raise InputError("object pose must be a 4x4 matrix")
        self.static = list(self.robot.fixtures if static is None else static)
        self.hand_link = hand_link
        self.supported = is_supported(self.obj, self.object_pose, self.static)
        self.parts = convex_parts(self.obj.mesh, self.params.decomposition)
        doc = MJCF(self.params, self.contact)
        doc.static(self.static)
        mass = doc.object_body(self.obj, self.parts, self.object_pose)
        self.arm = add_arm(doc, self.robot.model, self.hand, hand_link, hand_mount)
        hh = handles(self.hand, False, self.params.hand.for_hand(self.hand.name).coupling)
        self.rig = Rig(doc.xml(f"arm_{self.robot.name}"), self.hand, hh, self.params,
                       self.contact, mass)
        mj, m = self.rig.mj, self.rig.model
        J, A = mj.mjtObj.mjOBJ_JOINT, mj.mjtObj.mjOBJ_ACTUATOR
        ids = [mj.mj_name2id(m, J, c[0]) for c in self.arm.chain]
        self._qadr = np.array([m.jnt_qposadr[i] for i in ids])
        self._dadr = np.array([m.jnt_dofadr[i] for i in ids])
        self._var = np.array([c[1] for c in self.arm.chain])
        self._mult = np.array([c[2] for c in self.arm.chain])
        self._off = np.array([c[3] for c in self.arm.chain])
        self._act = np.array([mj.mj_name2id(m, A, n) for n in self.arm.actuators])
        self._scratch = mj.MjData(m)
        self._lift_cache: dict[bytes, tuple[np.ndarray, float]] = {}

    @classmethod
    def from_scene(cls, scene, contact: ContactModel | None = None,
                   params: PhysicsParams | None = None, obstacles: bool = True,
                   robot=None, hand=None, obj=None) -> ArmExecution:
        """Robot, hand, object pose, table, fixtures and (optionally) obstacles of a scene;
        ``robot``/``hand``/``obj``: already loaded ones to reuse."""
        from reachgrasp.robots.registry import load_robot

        robot = robot or load_robot(scene.robot)
        static = list(robot.fixtures) + ([scene.table] if scene.table is not None else [])
        if obstacles:
            static += list(scene.obstacles)
        return cls(robot, hand or scene.hand, obj or scene.object_spec, scene.object_pose,
                   scene.hand_link, static, contact, params, scene.hand_mount)

    def _set_arm(self, d, q: np.ndarray) -> None:
        d.qpos[self._qadr] = self._off + self._mult * np.asarray(q)[self._var]

    def hand_pose_at(self, q: np.ndarray) -> np.ndarray:
        """Hand root pose (4x4, base frame) at arm configuration ``q`` (kinematics only)."""
        mj, m, d = self.rig.mj, self.rig.model, self._scratch
        self._set_arm(d, q)
        mj.mj_kinematics(m, d)
        T = np.eye(4)
        T[:3, :3] = d.xmat[self.rig.hand_body].reshape(3, 3)
        T[:3, 3] = d.xpos[self.rig.hand_body]
        return T

    def cartesian_path(self, q0, displacement, n: int, iters: int = 100,
                       damping: float = 1e-4) -> tuple[np.ndarray, float]:
        """Configurations ``(n + 1, dof)`` moving the hand root by ``displacement`` (3,) m in
        the base frame from ``q0`` in ``n`` equal steps, orientation held (damped least
        squares on the simulated model), and the largest remaining error (m and rad)."""
        model = self.robot.model
        mj, m, d = self.rig.mj, self.rig.model, self._scratch
        lo = np.where(model.continuous, -np.inf, model.lower)
        hi = np.where(model.continuous, np.inf, model.upper)
        q = np.asarray(q0, float).copy()
        T0 = self.hand_pose_at(q)
        dx = np.asarray(displacement, float)
        jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        out, worst = [q.copy()], 0.0
        for k in range(1, n + 1):
            target = T0[:3, 3] + dx * k / n
            for _ in range(iters):
                T = self.hand_pose_at(q)
                e = np.concatenate([target - T[:3, 3], _rot_log(T0[:3, :3] @ T[:3, :3].T)])
                if np.linalg.norm(e) < 1e-7:
                    break
                mj.mj_comPos(m, d)
                mj.mj_jacBody(m, d, jp, jr, self.rig.hand_body)
                Jfull = np.vstack([jp, jr])[:, self._dadr] * self._mult
                Jq = np.zeros((6, model.dof))
                np.add.at(Jq.T, self._var, Jfull.T)
                q = _dls_step(q, Jq, e, lo, hi, damping)
            worst = max(worst, float(np.linalg.norm(e)))
            out.append(q.copy())
        return np.array(out), worst

    def straight_approach(self, q_grasp, distance: float = 0.1, n: int = 10) -> np.ndarray:
        """A path ``(n + 1, dof)`` ending at ``q_grasp``: the hand moves ``distance`` m along
        its approach direction (from the pre-grasp, pulled back by ``distance``, to the
        grasp), orientation held. Not collision-checked: for tests and benchmarks where no
        motion planner is at hand."""
        T = self.hand_pose_at(np.asarray(q_grasp, float))
        direction = T[:3, :3] @ self.hand.approach[:3, 2]
        back, _ = self.cartesian_path(q_grasp, -distance * direction, n)
        return back[::-1]

    def _approach_dofs(self, grasp_dofs: np.ndarray) -> np.ndarray:
        """Hand DOFs along the path: the grasp's start DOFs (``arm.approach_opening:
        pregrasp``) or every closing DOF at its open limit (``open``)."""
        if self.params.arm.approach_opening == "pregrasp":
            return grasp_dofs
        h = self.hand
        opened = np.where(h.dof_closing < 0, h.dof_limits[:, 1], h.dof_limits[:, 0])
        return np.where(h.dof_closing != 0, opened, grasp_dofs)

    def _lift_path(self, q: np.ndarray) -> tuple[np.ndarray, float]:
        key = np.round(q, 9).tobytes()
        if key not in self._lift_cache:
            a, p = self.params.arm, self.params.protocol
            self._lift_cache[key] = self.cartesian_path(q, [0.0, 0.0, p.lift_height_m],
                                                        max(1, a.lift_waypoints))
        return self._lift_cache[key]

    def run(self, path, grasp, approach_dofs=None) -> LiftResult:
        """Follow ``path`` (configurations, start to grasp), close, lift, hold.

        ``approach_dofs``: the hand DOFs along the path (e.g. the opening a motion plan was
        checked with, ``MotionPlan.hand_dofs``); the hand then preshapes to the grasp's
        pre-grasp DOFs at the grasp in ``arm.preshape_s`` and closes from there. Default:
        ``arm.approach_opening`` and no preshape."""
        model = self.robot.model
        spec = grasp_spec(grasp, self.hand)
        # continuous joints have no limits (their URDF bounds are only the sampling range)
        P = joint_path(path, model.dof, np.where(model.continuous, -np.inf, model.lower),
                       np.where(model.continuous, np.inf, model.upper))
        t0, c0 = clocks()
        rig, mj = self.rig, self.rig.mj
        d = rig.data
        mj.mj_resetData(rig.model, d)
        self._set_arm(d, P[0])
        d.ctrl[self._act] = P[0]
        if approach_dofs is None:
            start = self._approach_dofs(spec.need("start_dofs"))
        else:
            start = finite_array("approach DOFs", approach_dofs, spec.need("start_dofs").shape)
        rig.set_hand_joints(start)
        rig.hand_ctrl(start)
        rig.set_object_pose(self.object_pose)
        rig.set_object_floating(not self.supported)
        mj.mj_forward(rig.model, d)
        log = PhaseLog(rig)
        if self.supported and self.params.protocol.rest_s > 0:
            rig.run(self.params.protocol.rest_s)  # the object settles, the arm at the start
            log.end("rest")
        p_start = rig.grip().p_world
        a = self.params.arm
        times = time_path(P, a.max_joint_speed, rig.model.opt.timestep)
        total = float(times[-1])
        if len(P) > 1:
            def follow(s: float) -> None:
                t = s * total
                d.ctrl[self._act] = [np.interp(t, times, P[:, i]) for i in range(model.dof)]

            rig.run(total, follow)
        log.end("approach")
        rig.run(a.settle_s)
        log.end("settle")
        placement = float(np.linalg.norm(rig.grip().p_world - p_start))
        T_goal = self.object_pose @ spec.need("pose_object")
        T_act = rig.hand_pose()
        pose_err = float(np.linalg.norm(T_act[:3, 3] - T_goal[:3, 3]))
        rot_err = float(rotation_angle(T_act[:3, :3], T_goal[:3, :3]))
        if approach_dofs is not None and a.preshape_s > 0 and \
                not np.allclose(start, spec.need("start_dofs")):
            shape_from, shape_to = start.copy(), np.asarray(spec.need("start_dofs"), float)

            def preshape(s: float) -> None:
                rig.hand_ctrl(shape_from + (shape_to - shape_from) * s)

            rig.run(a.preshape_s, preshape)
            log.end("preshape")
            start = shape_to
        Q, lift_err = self._lift_path(P[-1])
        n = len(Q) - 1

        def lift(s: float) -> None:
            x = s * n
            i = min(int(x), n - 1)
            f = x - i
            d.ctrl[self._act] = (1 - f) * Q[i] + f * Q[i + 1]

        out = close_and_lift(rig, log, start, lift)
        unstable = rig.unstable()
        t1, c1 = clocks()
        c, p = self.params.contact, self.params.protocol
        return LiftResult(
            success=bool(out.drop < p.success_drop_m and not unstable),
            object_drop_m=out.drop, object_rotation_rad=out.rotation,
            object_lift_m=out.lift, placement_shift_m=placement,
            contact_model=self.contact.name, friction=self.contact.friction,
            condim=self.contact.condim(c), level="arm", sim_seconds=float(d.time),
            wall_seconds=t1 - t0, cpu_seconds=c1 - c0, object_mass_kg=rig.object_mass,
            phases=tuple(log.phases), early_stop=out.early_stop, unstable=unstable,
            supported=self.supported, convex_parts=len(self.parts),
            decomposition=self.parts.method, hand_position_error_m=pose_err,
            hand_rotation_error_rad=rot_err, lift_ik_error=lift_err, path_seconds=total)
