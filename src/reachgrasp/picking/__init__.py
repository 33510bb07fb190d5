"""reachgrasp.picking: from ranked grasps to a pick (``reachgrasp execute``, ``plan --execute``).

:mod:`~reachgrasp.picking.execution`: the grasps are tried in order by the motion planner
(:mod:`reachgrasp.motion`) until one has a full arm path, and that first valid grasp is
lift-tested in MuJoCo (:mod:`reachgrasp.physics`), by the hand alone (level a) or by the arm
along its path (level b). It sits between {motion, physics} and the studies of
:mod:`reachgrasp.evaluation`, which run it per scene.
"""
