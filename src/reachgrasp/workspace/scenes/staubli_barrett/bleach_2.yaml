name: staubli_barrett/bleach_2
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: ycb:021_bleach_cleanser
  xyz:
  - 0.8
  - 0.0
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - 0.583
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2487
  xyz:
  - 0.9265
  - -0.0905
  - 0.1243
  rpy:
  - 0.0
  - 0.0
  - 1.0204
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1282
  xyz:
  - 0.7178
  - 0.1626
  - 0.0641
