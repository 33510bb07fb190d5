name: staubli_barrett/pringles_8
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.62
  - 0.28
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -1.0468
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1888
  xyz:
  - 0.4374
  - 0.2686
  - 0.0944
  rpy:
  - 0.0
  - 0.0
  - 0.8352
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1422
  xyz:
  - 0.7676
  - 0.2822
  - 0.0711
