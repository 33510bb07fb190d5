name: staubli_barrett/shaving_7
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: cylinder:0.03:0.18
  xyz:
  - 0.35
  - 0.0
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -2.9209
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.275
  xyz:
  - 0.1697
  - -0.0296
  - 0.1375
  rpy:
  - 0.0
  - 0.0
  - 0.6512
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1415
  xyz:
  - 0.4964
  - -0.0309
  - 0.0708
