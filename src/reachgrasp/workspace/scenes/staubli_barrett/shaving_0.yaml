name: staubli_barrett/shaving_0
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: cylinder:0.03:0.18
  xyz:
  - 0.25
  - 0.25
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -0.9649
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2388
  xyz:
  - 0.0797
  - 0.291
  - 0.1194
  rpy:
  - 0.0
  - 0.0
  - 0.6037
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1311
  xyz:
  - 0.4283
  - 0.2014
  - 0.0655
