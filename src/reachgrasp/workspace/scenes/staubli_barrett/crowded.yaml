name: staubli_barrett/crowded
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.55
  - 0.15
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - 1.0655
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2479
  xyz:
  - 0.4071
  - 0.2688
  - 0.1239
  rpy:
  - 0.0
  - 0.0
  - 0.2951
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1471
  xyz:
  - 0.3872
  - 0.0792
  - 0.0735
- type: box
  name: box2
  size:
  - 0.07
  - 0.07
  - 0.2139
  xyz:
  - 0.5287
  - -0.0143
  - 0.107
  rpy:
  - 0.0
  - 0.0
  - 1.0147
- type: cylinder
  name: can3
  radius: 0.035
  length: 0.1268
  xyz:
  - 0.6625
  - 0.0255
  - 0.0634
- type: box
  name: box4
  size:
  - 0.07
  - 0.07
  - 0.2085
  xyz:
  - 0.6996
  - 0.1541
  - 0.1043
  rpy:
  - 0.0
  - 0.0
  - 1.0406
- type: cylinder
  name: can5
  radius: 0.035
  length: 0.1871
  xyz:
  - 0.5401
  - 0.3213
  - 0.0935
