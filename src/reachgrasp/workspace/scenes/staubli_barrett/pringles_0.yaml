name: staubli_barrett/pringles_0
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.25
  - 0.25
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - 2.4199
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2294
  xyz:
  - 0.3241
  - 0.3779
  - 0.1147
  rpy:
  - 0.0
  - 0.0
  - 0.703
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1821
  xyz:
  - 0.1749
  - 0.1124
  - 0.091
