name: staubli_barrett/bleach_7
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: ycb:021_bleach_cleanser
  xyz:
  - 0.35
  - 0.0
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -2.3384
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1827
  xyz:
  - 0.1984
  - 0.0662
  - 0.0914
  rpy:
  - 0.0
  - 0.0
  - 1.4289
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1467
  xyz:
  - 0.4708
  - -0.1066
  - 0.0733
