name: staubli_barrett/pringles_3
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.75
  - 0.4
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - -0.7088
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1702
  xyz:
  - 0.6446
  - 0.5255
  - 0.0851
  rpy:
  - 0.0
  - 0.0
  - 0.5826
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1549
  xyz:
  - 0.8386
  - 0.288
  - 0.0775
