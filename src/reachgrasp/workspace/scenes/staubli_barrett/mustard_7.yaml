name: staubli_barrett/mustard_7
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: ycb:006_mustard_bottle
  xyz:
  - 0.35
  - 0.0
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - 0.1087
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2542
  xyz:
  - 0.4283
  - -0.1323
  - 0.1271
  rpy:
  - 0.0
  - 0.0
  - 0.2379
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1754
  xyz:
  - 0.2897
  - 0.1696
  - 0.0877
