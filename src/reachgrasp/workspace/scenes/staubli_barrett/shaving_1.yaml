name: staubli_barrett/shaving_1
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: cylinder:0.03:0.18
  xyz:
  - 0.25
  - -0.3
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -2.8096
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.212
  xyz:
  - 0.3684
  - -0.3969
  - 0.106
  rpy:
  - 0.0
  - 0.0
  - 0.51
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1392
  xyz:
  - 0.0887
  - -0.2308
  - 0.0696
