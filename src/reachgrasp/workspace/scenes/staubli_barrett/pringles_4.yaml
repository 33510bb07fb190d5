name: staubli_barrett/pringles_4
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.75
  - -0.4
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -2.7031
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1554
  xyz:
  - 0.7633
  - -0.2468
  - 0.0777
  rpy:
  - 0.0
  - 0.0
  - 0.632
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.15
  xyz:
  - 0.6485
  - -0.5558
  - 0.075
