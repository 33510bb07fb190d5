# Barrett BH8-282 as modelled by GraspIt (units: metres, radians).
# Palm frame: origin on the palm contact face, +z toward the fingers (approach direction).
# Finger frames: y = outward along the knuckle, flexion about +x; a link points along its
# local +y when its joint is 0 and its inner (grasping) face is its local +z.
# Flexion DOF d drives proximal = d + 5 deg and distal = d/3 + 40 deg (breakaway in autograsp).
name: barrett
root: palm
approach: {xyz: [0, 0, 0], direction: [0, 0, 1]}
mount: {xyz: [0, 0, -0.080]}   # mounting face (arm flange), 80 mm behind the palm face
sample_spacing: 0.006
links:
  - name: palm
    material: plastic
    sample_spacing: 0.009
    collision:
      - {type: box, size: [0.060, 0.089, 0.012], xyz: [0, 0, -0.006]}
      - {type: cylinder, radius: 0.045, length: 0.071, xyz: [0, 0, -0.0475]}
  - {name: f1_knuckle, material: wood,
     collision: [{type: box, size: [0.024, 0.066, 0.025], xyz: [0, 0.025, -0.0135]}]}
  - {name: f1_proximal, material: wood,
     collision: [{type: box, size: [0.021, 0.070, 0.018], xyz: [0, 0.035, 0]}]}
  - {name: f1_distal, material: wood,
     collision: [{type: box, size: [0.020, 0.055, 0.016], xyz: [0, 0.0275, 0]}]}
  - {name: f2_knuckle, material: wood,
     collision: [{type: box, size: [0.024, 0.066, 0.025], xyz: [0, 0.025, -0.0135]}]}
  - {name: f2_proximal, material: wood,
     collision: [{type: box, size: [0.021, 0.070, 0.018], xyz: [0, 0.035, 0]}]}
  - {name: f2_distal, material: wood,
     collision: [{type: box, size: [0.020, 0.055, 0.016], xyz: [0, 0.0275, 0]}]}
  - {name: f3_proximal, material: wood,
     collision: [{type: box, size: [0.021, 0.070, 0.018], xyz: [0, 0.035, 0]}]}
  - {name: f3_distal, material: wood,
     collision: [{type: box, size: [0.020, 0.055, 0.016], xyz: [0, 0.0275, 0]}]}
joints:
  # ratio/offset: joint = ratio * dof + offset
  - {name: f1_spread, type: revolute, parent: palm, child: f1_knuckle, xyz: [0.025, 0, -0.001],
     axis: [0, 0, -1], dof: spread, ratio: 1.0, offset: 0.0}
  - {name: f1_prox, type: revolute, parent: f1_knuckle, child: f1_proximal, xyz: [0, 0.050, 0],
     axis: [1, 0, 0], dof: f1, ratio: 1.0, offset: 0.0872665}
  - {name: f1_dist, type: revolute, parent: f1_proximal, child: f1_distal, xyz: [0, 0.070, 0],
     axis: [1, 0, 0], dof: f1, ratio: 0.3333333333, offset: 0.6981317}
  - {name: f2_spread, type: revolute, parent: palm, child: f2_knuckle, xyz: [-0.025, 0, -0.001],
     axis: [0, 0, 1], dof: spread, ratio: 1.0, offset: 0.0}
  - {name: f2_prox, type: revolute, parent: f2_knuckle, child: f2_proximal, xyz: [0, 0.050, 0],
     axis: [1, 0, 0], dof: f2, ratio: 1.0, offset: 0.0872665}
  - {name: f2_dist, type: revolute, parent: f2_proximal, child: f2_distal, xyz: [0, 0.070, 0],
     axis: [1, 0, 0], dof: f2, ratio: 0.3333333333, offset: 0.6981317}
  - {name: f3_prox, type: revolute, parent: palm, child: f3_proximal, xyz: [0, -0.050, -0.001],
     rpy: [0, 0, 3.14159265358979], axis: [1, 0, 0], dof: f3, ratio: 1.0, offset: 0.0872665}
  - {name: f3_dist, type: revolute, parent: f3_proximal, child: f3_distal, xyz: [0, 0.070, 0],
     axis: [1, 0, 0], dof: f3, ratio: 0.3333333333, offset: 0.6981317}
dofs:
  # closing: direction autograsp moves the DOF (0 = held)
  - {name: spread, limits: [0.0, 3.14159265], default: 0.0, closing: 0}
  - {name: f1, limits: [0.0, 2.513], default: 0.0, closing: 1}
  - {name: f2, limits: [0.0, 2.513], default: 0.0, closing: 1}
  - {name: f3, limits: [0.0, 2.513], default: 0.0, closing: 1}
eigengrasps:
  origin: [1.13, 0.79, 0.79, 0.79]
  closing: 1          # index of the closing eigengrasp
  vectors:
    - [1, 0, 0, 0]    # EG0: spread
    - [0, 1, 1, 1]    # EG1: close all (normalised by the loader)
virtual_contacts:
  - {link: palm, xyz: [0.018, 0.028, 0], normal: [0, 0, 1]}
  - {link: palm, xyz: [-0.018, 0.028, 0], normal: [0, 0, 1]}
  - {link: palm, xyz: [0.018, -0.028, 0], normal: [0, 0, 1]}
  - {link: palm, xyz: [-0.018, -0.028, 0], normal: [0, 0, 1]}
  - {link: f1_proximal, xyz: [0, 0.022, 0.009], normal: [0, 0, 1]}
  - {link: f1_proximal, xyz: [0, 0.050, 0.009], normal: [0, 0, 1]}
  - {link: f1_distal, xyz: [0, 0.015, 0.008], normal: [0, 0, 1]}
  - {link: f1_distal, xyz: [0, 0.035, 0.008], normal: [0, 0, 1]}
  - {link: f1_distal, xyz: [0, 0.052, 0.006], normal: [0, 0.7071, 0.7071]}
  - {link: f2_proximal, xyz: [0, 0.022, 0.009], normal: [0, 0, 1]}
  - {link: f2_proximal, xyz: [0, 0.050, 0.009], normal: [0, 0, 1]}
  - {link: f2_distal, xyz: [0, 0.015, 0.008], normal: [0, 0, 1]}
  - {link: f2_distal, xyz: [0, 0.035, 0.008], normal: [0, 0, 1]}
  - {link: f2_distal, xyz: [0, 0.052, 0.006], normal: [0, 0.7071, 0.7071]}
  - {link: f3_proximal, xyz: [0, 0.022, 0.009], normal: [0, 0, 1]}
  - {link: f3_proximal, xyz: [0, 0.050, 0.009], normal: [0, 0, 1]}
  - {link: f3_distal, xyz: [0, 0.015, 0.008], normal: [0, 0, 1]}
  - {link: f3_distal, xyz: [0, 0.035, 0.008], normal: [0, 0, 1]}
  - {link: f3_distal, xyz: [0, 0.052, 0.006], normal: [0, 0.7071, 0.7071]}
