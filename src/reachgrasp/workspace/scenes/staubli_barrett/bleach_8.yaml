name: staubli_barrett/bleach_8
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: ycb:021_bleach_cleanser
  xyz:
  - 0.62
  - 0.28
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -0.9435
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1505
  xyz:
  - 0.6362
  - 0.4328
  - 0.0753
  rpy:
  - 0.0
  - 0.0
  - 1.4187
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1675
  xyz:
  - 0.5975
  - 0.1413
  - 0.0837
