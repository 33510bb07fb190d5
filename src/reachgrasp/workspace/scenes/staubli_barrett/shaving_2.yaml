name: staubli_barrett/shaving_2
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: cylinder:0.03:0.18
  xyz:
  - 0.8
  - 0.0
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - 2.8707
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2564
  xyz:
  - 0.7893
  - -0.1683
  - 0.1282
  rpy:
  - 0.0
  - 0.0
  - 0.9038
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.197
  xyz:
  - 0.7668
  - 0.1562
  - 0.0985
