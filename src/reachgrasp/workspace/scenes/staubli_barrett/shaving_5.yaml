name: staubli_barrett/shaving_5
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: cylinder:0.03:0.18
  xyz:
  - 0.5
  - 0.5
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - 1.0432
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2055
  xyz:
  - 0.6156
  - 0.4064
  - 0.1028
  rpy:
  - 0.0
  - 0.0
  - 0.6796
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1312
  xyz:
  - 0.3802
  - 0.6191
  - 0.0656
