# Staubli TX60L on a table in a walled cell, Barrett BH8-282 on the flange (primitive
# collision geometry, see staubli_barrett.urdf). Base frame on the table top. Metres, radians.
format: reachgrasp-robot
version: 1
name: staubli_barrett
description: Staubli TX60L + Barrett BH8-282 on a table in a walled cell
urdf: staubli_barrett.urdf
srdf: staubli_barrett.srdf
base: base_link
reach_link: link_6
tool: bh_grasp_frame
hand: {name: barrett, link: bh_palm_face}
fixtures:
  - {type: box, name: table, size: [1.5, 1.3, 0.05], xyz: [0.3, 0.0, -0.025]}
  - {type: box, name: wall_back, size: [0.05, 1.3, 1.5], xyz: [-0.45, 0.0, 0.75]}
  - {type: box, name: wall_front, size: [0.05, 1.3, 1.5], xyz: [1.05, 0.0, 0.75]}
  - {type: box, name: wall_left, size: [1.5, 0.05, 1.5], xyz: [0.3, 0.65, 0.75]}
  - {type: box, name: wall_right, size: [1.5, 0.05, 1.5], xyz: [0.3, -0.65, 0.75]}
grid: staubli-barrett-paper
# forearm level, palm facing down about 0.6 m above the table
ready: {joint_1: 0.0, joint_2: 0.0, joint_3: 1.57, joint_4: 0.0, joint_5: 1.57, joint_6: 0.0}
