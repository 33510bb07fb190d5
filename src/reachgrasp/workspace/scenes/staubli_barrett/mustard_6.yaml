name: staubli_barrett/mustard_6
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: ycb:006_mustard_bottle
  xyz:
  - 0.5
  - -0.5
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - 2.9447
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2191
  xyz:
  - 0.6726
  - -0.4903
  - 0.1096
  rpy:
  - 0.0
  - 0.0
  - 1.3441
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1583
  xyz:
  - 0.3669
  - -0.5923
  - 0.0791
