name: staubli_barrett/mustard_5
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: ycb:006_mustard_bottle
  xyz:
  - 0.5
  - 0.5
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -0.2685
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2419
  xyz:
  - 0.3707
  - 0.4389
  - 0.1209
  rpy:
  - 0.0
  - 0.0
  - 1.3038
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1862
  xyz:
  - 0.6362
  - 0.4652
  - 0.0931
