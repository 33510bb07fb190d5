name: fetch/shaving_1
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: cylinder:0.03:0.18
  xyz:
  - 0.86
  - 0.0
  - 0.75
  rpy:
  - 0.0
  - 0.0
  - -0.2209
table:
  type: box
  name: table
  size:
  - 0.57
  - 1.0
  - 0.75
  xyz:
  - 1.025
  - 0.0
  - 0.375
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1941
  xyz:
  - 1.0376
  - 0.0146
  - 0.847
  rpy:
  - 0.0
  - 0.0
  - 0.7008
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.2019
  xyz:
  - 0.672
  - 0.0064
  - 0.8509
