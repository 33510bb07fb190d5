name: staubli_barrett/shaving_8
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: cylinder:0.03:0.18
  xyz:
  - 0.62
  - 0.28
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -0.6088
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2014
  xyz:
  - 0.4818
  - 0.3964
  - 0.1007
  rpy:
  - 0.0
  - 0.0
  - 0.1482
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1303
  xyz:
  - 0.7614
  - 0.1567
  - 0.0652
