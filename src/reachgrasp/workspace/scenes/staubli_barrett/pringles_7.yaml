name: staubli_barrett/pringles_7
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.35
  - 0.0
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - 2.1868
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1783
  xyz:
  - 0.491
  - 0.0072
  - 0.0892
  rpy:
  - 0.0
  - 0.0
  - 1.3385
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.139
  xyz:
  - 0.2016
  - -0.0462
  - 0.0695
