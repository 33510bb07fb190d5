name: staubli_barrett/bleach_3
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: ycb:021_bleach_cleanser
  xyz:
  - 0.75
  - 0.4
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -0.1079
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1679
  xyz:
  - 0.6291
  - 0.2785
  - 0.084
  rpy:
  - 0.0
  - 0.0
  - 1.3555
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.138
  xyz:
  - 0.8378
  - 0.5116
  - 0.069
