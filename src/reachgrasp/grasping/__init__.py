"""reachgrasp.grasping: GraspIt-style grasp planning (hands, objects, contacts, quality,
energies, simulated annealing).

Main entry points (import from the submodules)::

    from reachgrasp.grasping.hands import load_hand            # hands as YAML data
    from reachgrasp.grasping.objects import load_object        # meshes, YCB, primitives, mug
    from reachgrasp.grasping.planner import GraspPlanner, PlannerConfig, plan_grasps
    from reachgrasp.grasping.energies import Energy, register_energy, get_energy
    from reachgrasp.grasping.quality import epsilon_6d

Frames and units: metres and radians; hand poses are the hand root link in the object frame
unless named ``*_world``. Energies keep GraspIt's numbers by working in millimetres inside.
"""
