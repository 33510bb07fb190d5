name: staubli_barrett/mustard_8
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: ycb:006_mustard_bottle
  xyz:
  - 0.62
  - 0.28
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -2.5614
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1983
  xyz:
  - 0.6743
  - 0.4099
  - 0.0991
  rpy:
  - 0.0
  - 0.0
  - 0.299
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1945
  xyz:
  - 0.5505
  - 0.1135
  - 0.0973
