name: staubli_barrett/shaving_6
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: cylinder:0.03:0.18
  xyz:
  - 0.5
  - -0.5
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - 1.1451
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2065
  xyz:
  - 0.4991
  - -0.352
  - 0.1033
  rpy:
  - 0.0
  - 0.0
  - 0.6522
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1543
  xyz:
  - 0.5415
  - -0.6517
  - 0.0771
