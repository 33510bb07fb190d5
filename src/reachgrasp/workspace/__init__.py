"""reachgrasp.workspace: a robot, its reachability map and the grasp planner, joined.

* :mod:`~reachgrasp.workspace.scene`: scene files (robot, map, hand, object pose, table,
  obstacles; bundled ones in ``scenes/<robot>/*.yaml``);
* :mod:`~reachgrasp.workspace.prepare`: a scene made ready for planning (obstacles embedded
  in the map, the arm rule, the full-scene collision checker);
* :mod:`~reachgrasp.workspace.energy`: the paper's reachability-aware energy (SA-Ours);
* :mod:`~reachgrasp.workspace.verify`: the truth check of grasps by collision-aware IK;
* :mod:`~reachgrasp.workspace.planning`: planning in a scene, typed results;
* :mod:`~reachgrasp.workspace.ranking`: ranking an existing grasp list.

Frames: the robot's base frame unless a name says otherwise; metres and radians.
"""
