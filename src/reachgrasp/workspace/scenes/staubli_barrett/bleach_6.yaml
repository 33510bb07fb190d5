name: staubli_barrett/bleach_6
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: ycb:021_bleach_cleanser
  xyz:
  - 0.5
  - -0.5
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -0.9087
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.157
  xyz:
  - 0.3595
  - -0.554
  - 0.0785
  rpy:
  - 0.0
  - 0.0
  - 0.2919
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1506
  xyz:
  - 0.6615
  - -0.4764
  - 0.0753
