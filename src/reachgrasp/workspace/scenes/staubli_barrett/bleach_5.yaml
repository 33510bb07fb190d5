name: staubli_barrett/bleach_5
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: ycb:021_bleach_cleanser
  xyz:
  - 0.5
  - 0.5
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - 2.7993
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2038
  xyz:
  - 0.4003
  - 0.6361
  - 0.1019
  rpy:
  - 0.0
  - 0.0
  - 0.2118
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.2036
  xyz:
  - 0.613
  - 0.352
  - 0.1018
