name: staubli_barrett/bleach_4
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: ycb:021_bleach_cleanser
  xyz:
  - 0.75
  - -0.4
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -2.4941
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2609
  xyz:
  - 0.863
  - -0.5451
  - 0.1305
  rpy:
  - 0.0
  - 0.0
  - 1.4686
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1508
  xyz:
  - 0.6029
  - -0.3351
  - 0.0754
