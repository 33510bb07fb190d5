# Fetch parallel-jaw gripper (units: metres, radians). Root frame: gripper_link, whose
# origin is the pad centre (tool point); approach along +x. Each finger travels 0..0.05 m
# (opening 0..0.10 m); the single DOF is the travel of each finger. One motor closes both
# fingers symmetrically (centring: the object is re-centred between the pads).
name: fetch_gripper
root: gripper_link
approach: {xyz: [-0.032, 0, 0], direction: [1, 0, 0]}
mount: {xyz: [-0.16645, 0, 0]}   # wrist_roll_link (gripper_axis joint is 0.16645 m along x)
sample_spacing: 0.005
links:
  - name: gripper_link
    material: plastic
    sample_spacing: 0.009
    collision:
      - {type: box, size: [0.122, 0.126, 0.080], xyz: [-0.093, 0, 0]}
  - {name: r_gripper_finger_link, material: rubber,
     collision: [{type: box, size: [0.060, 0.0143, 0.0264], xyz: [0, -0.008275, 0]}]}
  - {name: l_gripper_finger_link, material: rubber,
     collision: [{type: box, size: [0.060, 0.0143, 0.0264], xyz: [0, 0.008275, 0]}]}
joints:
  - {name: r_gripper_finger_joint, type: prismatic, parent: gripper_link,
     child: r_gripper_finger_link, xyz: [0, 0.015425, 0], axis: [0, 1, 0], dof: fingers}
  - {name: l_gripper_finger_joint, type: prismatic, parent: gripper_link,
     child: l_gripper_finger_link, xyz: [0, -0.015425, 0], axis: [0, -1, 0], dof: fingers}
dofs:
  - {name: fingers, limits: [0.0, 0.05], default: 0.05, closing: -1, centring: true}
eigengrasps:
  origin: [0.025]
  closing: 0
  vectors: [[1]]
  limits: [[-0.025, 0.025]]
virtual_contacts:
  - {link: r_gripper_finger_link, xyz: [0.015, -0.015425, 0], normal: [0, -1, 0]}
  - {link: r_gripper_finger_link, xyz: [-0.015, -0.015425, 0], normal: [0, -1, 0]}
  - {link: l_gripper_finger_link, xyz: [0.015, 0.015425, 0], normal: [0, 1, 0]}
  - {link: l_gripper_finger_link, xyz: [-0.015, 0.015425, 0], normal: [0, 1, 0]}
  - {link: gripper_link, xyz: [-0.032, 0, 0], normal: [1, 0, 0]}
