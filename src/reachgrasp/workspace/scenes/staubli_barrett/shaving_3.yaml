name: staubli_barrett/shaving_3
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: cylinder:0.03:0.18
  xyz:
  - 0.75
  - 0.4
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -2.1364
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1626
  xyz:
  - 0.6112
  - 0.344
  - 0.0813
  rpy:
  - 0.0
  - 0.0
  - 0.8541
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1722
  xyz:
  - 0.8911
  - 0.3832
  - 0.0861
