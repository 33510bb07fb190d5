# Franka Panda parallel gripper, simplified (units: metres, radians): proof of the format.
# Root frame: panda_hand; fingers at z = 0.0584 slide along +-y, 0..0.04 m each.
name: panda_gripper
root: panda_hand
approach: {xyz: [0, 0, 0.058], direction: [0, 0, 1]}
mount: {rpy: [0, 0, 0.785398]}   # panda_link8 (the hand is mounted at -45 deg about z)
sample_spacing: 0.005
links:
  - name: panda_hand
    material: plastic
    collision:
      - {type: box, size: [0.045, 0.204, 0.058], xyz: [0, 0, 0.029]}
  - {name: panda_leftfinger, material: rubber,
     collision: [{type: box, size: [0.020, 0.012, 0.045], xyz: [0, 0.006, 0.0225]}]}
  - {name: panda_rightfinger, material: rubber,
     collision: [{type: box, size: [0.020, 0.012, 0.045], xyz: [0, -0.006, 0.0225]}]}
joints:
  - {name: panda_finger_joint1, type: prismatic, parent: panda_hand, child: panda_leftfinger,
     xyz: [0, 0, 0.0584], axis: [0, 1, 0], dof: finger1}
  - {name: panda_finger_joint2, type: prismatic, parent: panda_hand, child: panda_rightfinger,
     xyz: [0, 0, 0.0584], axis: [0, -1, 0], dof: finger2}
dofs:
  - {name: finger1, limits: [0.0, 0.04], default: 0.04, closing: -1}
  - {name: finger2, limits: [0.0, 0.04], default: 0.04, closing: -1}
eigengrasps:
  origin: [0.02, 0.02]
  closing: 0
  vectors: [[1, 1]]
  limits: [[-0.0283, 0.0283]]
virtual_contacts:
  - {link: panda_leftfinger, xyz: [0, 0, 0.015], normal: [0, -1, 0]}
  - {link: panda_leftfinger, xyz: [0, 0, 0.035], normal: [0, -1, 0]}
  - {link: panda_rightfinger, xyz: [0, 0, 0.015], normal: [0, 1, 0]}
  - {link: panda_rightfinger, xyz: [0, 0, 0.035], normal: [0, 1, 0]}
  - {link: panda_hand, xyz: [0, 0, 0.058], normal: [0, 0, 1]}
