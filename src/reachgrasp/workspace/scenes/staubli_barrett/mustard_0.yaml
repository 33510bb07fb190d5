name: staubli_barrett/mustard_0
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: ycb:006_mustard_bottle
  xyz:
  - 0.25
  - 0.25
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - 1.3819
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1693
  xyz:
  - 0.4123
  - 0.2951
  - 0.0846
  rpy:
  - 0.0
  - 0.0
  - 1.3499
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1562
  xyz:
  - 0.118
  - 0.1854
  - 0.0781
