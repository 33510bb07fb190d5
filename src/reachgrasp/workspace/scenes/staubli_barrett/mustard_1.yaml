name: staubli_barrett/mustard_1
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: ycb:006_mustard_bottle
  xyz:
  - 0.25
  - -0.3
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -1.1263
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2487
  xyz:
  - 0.0988
  - -0.3432
  - 0.1244
  rpy:
  - 0.0
  - 0.0
  - 1.2292
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1369
  xyz:
  - 0.3807
  - -0.2418
  - 0.0684
