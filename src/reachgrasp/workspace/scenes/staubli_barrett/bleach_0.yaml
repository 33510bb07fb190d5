name: staubli_barrett/bleach_0
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: ycb:021_bleach_cleanser
  xyz:
  - 0.25
  - 0.25
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -0.1097
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2049
  xyz:
  - 0.172
  - 0.101
  - 0.1025
  rpy:
  - 0.0
  - 0.0
  - 0.9795
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1752
  xyz:
  - 0.3206
  - 0.3795
  - 0.0876
