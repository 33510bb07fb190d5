name: staubli_barrett/mustard_3
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: ycb:006_mustard_bottle
  xyz:
  - 0.75
  - 0.4
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -2.75
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1818
  xyz:
  - 0.569
  - 0.4288
  - 0.0909
  rpy:
  - 0.0
  - 0.0
  - 0.9041
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1478
  xyz:
  - 0.9053
  - 0.3726
  - 0.0739
