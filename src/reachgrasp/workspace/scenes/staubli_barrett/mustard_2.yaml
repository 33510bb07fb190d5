name: staubli_barrett/mustard_2
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: ycb:006_mustard_bottle
  xyz:
  - 0.8
  - 0.0
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -1.6732
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.258
  xyz:
  - 0.6803
  - 0.0909
  - 0.129
  rpy:
  - 0.0
  - 0.0
  - 1.4072
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1886
  xyz:
  - 0.9063
  - -0.127
  - 0.0943
