name: staubli_barrett/pringles_5
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.5
  - 0.5
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - 2.6857
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2096
  xyz:
  - 0.6573
  - 0.4136
  - 0.1048
  rpy:
  - 0.0
  - 0.0
  - 0.3984
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1765
  xyz:
  - 0.3314
  - 0.5395
  - 0.0883
