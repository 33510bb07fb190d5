name: staubli_barrett/bleach_1
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: ycb:021_bleach_cleanser
  xyz:
  - 0.25
  - -0.3
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - 0.1613
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1507
  xyz:
  - 0.0643
  - -0.2763
  - 0.0754
  rpy:
  - 0.0
  - 0.0
  - 0.6868
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.2035
  xyz:
  - 0.3923
  - -0.2753
  - 0.1017
