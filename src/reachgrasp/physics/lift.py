"""Level (a), the paper's lift test: the hand alone, placed at the grasp pose, closes and lifts.

The hand root is a free body welded to a mocap target (a floating base with finite stiffness,
gravity-compensated). Protocol (``params.protocol``): an object on a support first rests
alone for ``rest_s`` (the hand parked away); then the hand is placed and held still for
``settle_s`` (the placement check), ramp the DOF command to the closed limits over
``close_s``, squeeze for ``squeeze_s``, raise the target ``lift_height_m`` straight up
(world +z, minimum-jerk) in ``lift_s``, hold ``hold_s``. Success: the object's centre of mass
moved less than ``success_drop_m`` in the hand frame between the start of the lift and the
end. An object that no static shape supports floats (gravity compensated) until the lift.

    test = HandLiftTest("fetch_gripper", "cylinder:0.0375:0.25")
    result = test.run(grasp)            # a planner Grasp or a grasps.json entry
"""

from __future__ import annotations

import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.geometry.shapes import Shape
from reachgrasp.physics.decomposition import convex_parts
from reachgrasp.physics.hand_mjcf import add_hand, handles
from reachgrasp.physics.inputs import grasp_spec, resolve
from reachgrasp.physics.mjcf import MJCF
from reachgrasp.physics.params import ContactModel, PhysicsParams, load_params
from reachgrasp.physics.results import LiftResult
from reachgrasp.physics.sim import PhaseLog, Rig, clocks, close_and_lift
from reachgrasp.transforms import check_finite, matrix_to_quat

__all__ = ["HandLiftTest", "lift_grasps", "is_supported"]

SUPPORT_PROBE_M = 0.003  # a static shape within this distance below the object supports it


def is_supported(obj, T_world: np.ndarray, shapes: list[Shape]) -> bool:
    """Whether a static shape lies just under the object's lowest vertex (world z down)."""
    V = np.asarray(obj.mesh.vertices) @ T_world[:3, :3].T + T_world[:3, 3]
    low = V[np.argmin(V[:, 2])] - [0.0, 0.0, SUPPORT_PROBE_M]
    return any(float(s.signed_distance(low[None])[0]) < 0 for s in shapes)


class HandLiftTest:
    """A compiled hand-object model for one contact model; :meth:`run` tests one grasp.

    ``object_pose``: object frame in the world (4x4, default identity: the planner's object
    frame, z up); ``static``: fixed shapes in the world (table, floor); ``supported``:
    whether the object rests on them (None: decided by :func:`is_supported`).
    """

    def __init__(self, hand, obj, contact: ContactModel | None = None,
                 params: PhysicsParams | None = None, object_pose: np.ndarray | None = None,
                 static: list[Shape] | None = None, supported: bool | None = None):
        self.params = params or load_params()
        self.contact = contact or self.params.default_contact()
        self.hand, self.obj = resolve(hand, obj)
        self.object_pose = (np.eye(4) if object_pose is None
                            else check_finite("object pose", object_pose))
        if self.object_pose.shape != (4, 4):
            raise InputError("object pose must be a 4x4 matrix")
        self.static = list(static or [])
        self.supported = (is_supported(self.obj, self.object_pose, self.static)
                          if supported is None else bool(supported))
        self.parts = convex_parts(self.obj.mesh, self.params.decomposition)
        doc = MJCF(self.params, self.contact)
        doc.static(self.static)
        mass = doc.object_body(self.obj, self.parts, self.object_pose)
        away = np.eye(4)
        away[:3, 3] = self.object_pose[:3, 3] + [0.0, 0.0, 1.0]
        doc.world += add_hand(doc, self.hand, away, floating=True)
        hh = handles(self.hand, True, self.params.hand.for_hand(self.hand.name).coupling)
        self.rig = Rig(doc.xml(f"lift_{self.hand.name}"), self.hand, hh, self.params,
                       self.contact, mass)
        m = self.rig.model
        self._mocap = int(m.body_mocapid[self.rig.mj.mj_name2id(
            m, self.rig.mj.mjtObj.mjOBJ_BODY, "hand_target")])
        self._free = int(m.jnt_qposadr[self.rig.mj.mj_name2id(
            m, self.rig.mj.mjtObj.mjOBJ_JOINT, "hand_free")])

    @classmethod
    def from_scene(cls, scene, contact: ContactModel | None = None,
                   params: PhysicsParams | None = None, robot=None, obstacles: bool = False,
                   hand=None, obj=None) -> HandLiftTest:
        """The scene's hand and object at its object pose (robot base frame), on its table
        and the robot's fixtures; ``obstacles`` adds the runtime obstacles (off: the paper's
        hand-alone test). ``robot``/``hand``/``obj``: already loaded ones to reuse."""
        from reachgrasp.robots.registry import load_robot

        robot = robot or load_robot(scene.robot)
        static = list(robot.fixtures) + ([scene.table] if scene.table is not None else [])
        if obstacles:
            static += list(scene.obstacles)
        return cls(hand or scene.hand, obj or scene.object_spec, contact, params,
                   object_pose=scene.object_pose, static=static)

    def _reset(self) -> None:
        """Fresh state: the object at its pose, the hand parked 1 m above it."""
        rig = self.rig
        rig.mj.mj_resetData(rig.model, rig.data)
        rig.set_object_pose(self.object_pose)
        rig.set_object_floating(not self.supported)
        rig.mj.mj_forward(rig.model, rig.data)

    def _place_hand(self, T_hand: np.ndarray, dofs: np.ndarray) -> None:
        rig = self.rig
        d = rig.data
        x, y, z, w = matrix_to_quat(T_hand[:3, :3])
        d.mocap_pos[self._mocap] = T_hand[:3, 3]
        d.mocap_quat[self._mocap] = [w, x, y, z]
        d.qpos[self._free:self._free + 7] = [*T_hand[:3, 3], w, x, y, z]
        d.qvel[:] = 0.0
        rig.set_hand_joints(dofs)
        rig.hand_ctrl(dofs)
        rig.mj.mj_forward(rig.model, d)

    def _place(self, T_hand: np.ndarray, dofs: np.ndarray) -> None:
        self._reset()
        self._place_hand(T_hand, dofs)

    def run(self, grasp) -> LiftResult:
        """Lift test of ``grasp`` (Grasp, grasps.json entry or GraspSpec; object frame)."""
        spec = grasp_spec(grasp, self.hand)
        t0, c0 = clocks()
        T_hand = self.object_pose @ spec.need("pose_object")
        rig, p = self.rig, self.params.protocol
        self._reset()
        log = PhaseLog(rig)
        if self.supported and p.rest_s > 0:
            rig.run(p.rest_s)  # the object alone settles on its support
            log.end("rest")
        self._place_hand(T_hand, spec.need("start_dofs"))
        log.mark()
        rig.run(p.settle_s)
        log.end("settle")
        placement = log.phases[-1].object_world_shift_m
        z0 = T_hand[2, 3]
        mocap = self._mocap

        def lift(s: float) -> None:
            rig.data.mocap_pos[mocap, 2] = z0 + p.lift_height_m * s

        out = close_and_lift(rig, log, spec.need("start_dofs"), lift)
        unstable = rig.unstable()
        t1, c1 = clocks()
        c = self.params.contact
        return LiftResult(
            success=bool(out.drop < p.success_drop_m and not unstable),
            object_drop_m=out.drop, object_rotation_rad=out.rotation,
            object_lift_m=out.lift, placement_shift_m=placement,
            contact_model=self.contact.name, friction=self.contact.friction,
            condim=self.contact.condim(c), level="hand", sim_seconds=float(rig.data.time),
            wall_seconds=t1 - t0, cpu_seconds=c1 - c0, object_mass_kg=rig.object_mass,
            phases=tuple(log.phases), early_stop=out.early_stop, unstable=unstable,
            supported=self.supported, convex_parts=len(self.parts),
            decomposition=self.parts.method)


def lift_grasps(hand, obj, grasps, contacts: list[ContactModel] | None = None,
                params: PhysicsParams | None = None,
                **kwargs) -> dict[ContactModel, list[LiftResult]]:
    """Lift every grasp under every contact model (default: the four of
    :func:`~reachgrasp.physics.params.contact_models`); ``kwargs`` go to
    :class:`HandLiftTest` (object_pose, static, supported)."""
    from reachgrasp.physics.params import contact_models

    hand, obj = resolve(hand, obj)
    out = {}
    for cm in contacts or contact_models():
        test = HandLiftTest(hand, obj, cm, params, **kwargs)
        out[cm] = [test.run(g) for g in grasps]
    return out
