name: staubli_barrett/shaving_4
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: cylinder:0.03:0.18
  xyz:
  - 0.75
  - -0.4
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - 1.2822
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2088
  xyz:
  - 0.8874
  - -0.4412
  - 0.1044
  rpy:
  - 0.0
  - 0.0
  - 1.1396
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1351
  xyz:
  - 0.579
  - -0.406
  - 0.0676
