# Physics parameters of the MuJoCo lift tests (reachgrasp.physics).
# Units: metres, kilograms, seconds, newtons, radians. Loaded into
# reachgrasp.physics.params.PhysicsParams; every key is optional in a user file (a user file
# overrides these defaults key by key: `load_params("mine.yaml")`).

# --- integration ---------------------------------------------------------------------------
timestep: 0.001            # s; MuJoCo step. At 2 ms a grasp held by a hand on a 6-8 joint arm
                           # (level b) often slipped where 1 ms and 0.5 ms agree that it holds
integrator: implicitfast   # Euler | implicit | implicitfast | RK4
solver:
  cone: elliptic           # elliptic friction cones (pyramidal under-resists slip in grasps)
  impratio: 10.0           # frictional-to-normal impedance ratio; > 1 stops creeping slip
  iterations: 100          # main solver iterations per step
  tolerance: 1.0e-8
  noslip_iterations: 10    # MuJoCo's no-slip pass: removes the slow creep of soft friction
                           # constraints under a steady load (0 = off)
  # multiccd: several contact points per convex pair (MuJoCo 4's default), so a flat pad on a
  # flat face or along a cylinder's side touches over a patch, as in other rigid-body
  # simulators' contact manifolds. false: one point per pair; flat-on-flat contacts then
  # push at arbitrary corners and twist the object even in a centred grasp.
  multiccd: true

# --- contacts ------------------------------------------------------------------------------
# Two contact models between hand and object, each run at a sliding friction coefficient mu:
#   rigid: condim 3, Coulomb friction at each contact point and no torsional friction: where
#          a finger touches at a single point (curved surfaces, edges) a two-finger grasp can
#          swivel about the line between the fingers;
#   soft:  a soft-finger patch, condim 4 (torsional friction) or 6 (plus rolling). The
#          torsional coefficient (m) is (3 pi / 16) * mu * patch_radius: the largest friction
#          moment per newton of normal force of a circular patch with Hertzian pressure.
contact:
  model: soft              # default model: rigid | soft
  friction: 1.0            # default hand-object sliding friction mu
  patch_radius: 0.01       # m; soft-finger contact patch radius
  soft_condim: 4           # 4 (torsional) or 6 (torsional + rolling)
  rolling: 0.0             # m; rolling friction coefficient (used with soft_condim 6)
  solref: [0.01, 1.0]      # time constant (s), damping ratio of hand-object contacts
  solimp: [0.95, 0.99, 0.001, 0.5, 2.0]
  margin: 0.0              # m; contact detection margin
  support_friction: 0.6    # object against table / floor / obstacles (condim 3)

# --- object --------------------------------------------------------------------------------
# Mass: mass_kg when given, else density * volume of the mesh (watertight meshes; otherwise the
# summed volume of the convex parts). Inertia: that of the mesh (or of the parts) filled
# uniformly, scaled to the mass, about the centre of mass. 1000 kg/m^3 is water; the YCB
# mustard (603 g) and bleach (1131 g) bottles average 860 and 1160 kg/m^3 over our meshes.
object:
  density: 1000.0          # kg/m^3
  mass_kg: null            # fixed mass instead of the density rule
  min_mass_kg: 0.02        # floor for tiny or hollow meshes

# --- convex decomposition of the object mesh (collision shape) -----------------------------
# method: auto = the convex hull when the mesh fills at least convex_fill of it, else V-HACD
# (trimesh.decomposition via vhacdx); vhacd = always V-HACD; coacd = CoACD (pip install coacd;
# closer fit, much slower on non-watertight meshes). Results are cached on disk by mesh hash.
decomposition:
  method: auto
  convex_fill: 0.98        # volume(mesh) / volume(hull) at or above which the hull is used
  max_hulls: 16            # V-HACD maxConvexHulls / CoACD max_convex_hull
  resolution: 100000       # V-HACD voxel count
  coacd_threshold: 0.05    # CoACD concavity threshold
  min_part_volume: 1.0e-9  # m^3; smaller parts are dropped

# --- hand ----------------------------------------------------------------------------------
# Each hand joint is a position servo whose target follows its DOF command through the
# coupling of the hand file (joint = ratio * dof + offset); the command ramps from the start
# posture to the DOF's closed limit, so a finger that touches stops with its force limit.
# coupling: per_joint = one servo per joint, so each link stops where it touches, as in the
# planner's autograsp (a blocked proximal link stops while its distal joint keeps closing:
# GraspIt's breakaway; each Fetch finger stops on its own side of an off-centre object);
# rigid = equality constraints hold every coupled joint at ratio * dof + offset and one servo
# drives each DOF (a mechanically tied gripper: the first finger to touch stops the other).
# hold_fraction: after the squeeze, each servo's target is set to hold the posture it reached
# with this fraction of its force limit (a non-backdrivable drive, like the Barrett's worm
# gears): a finger pushed open then resists with its stiffness instead of yielding at the
# limit. 0 keeps the closing command: with every finger at its force limit, the object and
# the fingers can then drift together under any sideways load.
hand:
  density: 1000.0          # kg/m^3 of the link primitives (unless link_mass gives a mass)
  gravity_compensation: true
  coupling: per_joint
  hold_fraction: 0.8
  prismatic: {kp: 3000.0, force_limit: 60.0, damping: 30.0, armature: 0.01}   # N/m, N, N s/m
  revolute: {kp: 20.0, force_limit: 2.0, damping: 0.3, armature: 0.001}       # N m/rad, N m
  weld_solref: [0.01, 1.0] # floating base: weld of the hand root to its mocap target
  per_hand:                # overrides by hand name: any key above, and link_mass (kg)
    fetch_gripper:
      prismatic: {force_limit: 60.0}            # Fetch URDF finger effort
    barrett:
      link_mass: {palm: 0.506, f1_knuckle: 0.141, f2_knuckle: 0.141, f1_proximal: 0.062,
                  f2_proximal: 0.062, f3_proximal: 0.062, f1_distal: 0.041,
                  f2_distal: 0.041, f3_distal: 0.041}

# --- arm (level b) -------------------------------------------------------------------------
arm:
  kp_revolute: 3000.0      # N m/rad
  kv_revolute: 150.0       # N m s/rad
  kp_prismatic: 50000.0    # N/m
  kv_prismatic: 5000.0     # N s/m
  armature: 0.1            # kg m^2 (or kg) added to every arm joint
  density: 500.0           # kg/m^3 of the arm primitives
  gravity_compensation: true
  max_joint_speed: 1.0     # rad/s (m/s for prismatic) when timing the given path
  approach_opening: pregrasp  # hand DOFs along the path: pregrasp (the grasp's pre-grasp
                           # DOFs, as the motion planner checks them) or open (closing DOFs
                           # at their open limits; closing then starts from there)
  settle_s: 0.4            # s at the grasp configuration before closing
  preshape_s: 0.3          # s to bring the hand from the opening it approached with (a
                           # motion plan's) to the grasp's pre-grasp DOFs before closing,
                           # so that it closes as at level (a); 0: close from the opening
  lift_waypoints: 10       # IK waypoints of the Cartesian lift

# --- test protocol -------------------------------------------------------------------------
protocol:
  rest_s: 0.3              # an object on a support first settles alone (mesh bottoms that
                           # dip into the table rise out of it before the hand comes)
  settle_s: 0.1            # hand placed, fingers still: the placement check
  close_s: 0.6             # DOF command ramp from the start posture to closed
  squeeze_s: 0.4           # command held closed before lifting
  lift_height_m: 0.2       # lifted straight up (minimum-jerk profile) ...
  lift_s: 1.0              # ... in this time
  hold_s: 2.0              # then held still
  success_drop_m: 0.02     # success: object moved less than this relative to the hand
  early_stop_m: 0.1        # stop once the object is this far from its grip (already failed)

# --- proof lift (reachgrasp.picking.execution) -----------------------------------------
# A pick that proves its grasps (plan --execute, the pick studies) lifts each one with the
# hand alone before its plan attempt, under this contact model; the grasp is proven when the
# object moves less than max_drop_m. Half the default friction and half the lift test's
# success distance: a proven grasp holds with a margin.
proof:
  model: soft
  friction: 0.5
  max_drop_m: 0.01
