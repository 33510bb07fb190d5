name: fetch/pringles_2
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.76
  - 0.4
  - 0.75
  rpy:
  - 0.0
  - 0.0
  - -1.1748
table:
  type: box
  name: table
  size:
  - 0.57
  - 1.0
  - 0.75
  xyz:
  - 0.925
  - 0.4
  - 0.375
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.201
  xyz:
  - 0.7351
  - 0.5747
  - 0.8505
  rpy:
  - 0.0
  - 0.0
  - 0.8795
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1427
  xyz:
  - 0.8597
  - 0.2392
  - 0.8213
