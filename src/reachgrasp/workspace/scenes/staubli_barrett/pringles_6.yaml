name: staubli_barrett/pringles_6
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.5
  - -0.5
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -0.4815
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1789
  xyz:
  - 0.3827
  - -0.6373
  - 0.0894
  rpy:
  - 0.0
  - 0.0
  - 0.5783
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1874
  xyz:
  - 0.5987
  - -0.3417
  - 0.0937
