name: staubli_barrett/pringles_2
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.8
  - 0.0
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -1.5383
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1542
  xyz:
  - 0.9459
  - 0.0886
  - 0.0771
  rpy:
  - 0.0
  - 0.0
  - 1.0583
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1385
  xyz:
  - 0.7105
  - -0.1305
  - 0.0693
