name: staubli_barrett/mustard_4
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: ycb:006_mustard_bottle
  xyz:
  - 0.75
  - -0.4
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -2.2523
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2214
  xyz:
  - 0.7683
  - -0.2337
  - 0.1107
  rpy:
  - 0.0
  - 0.0
  - 1.4171
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1866
  xyz:
  - 0.6707
  - -0.5436
  - 0.0933
