name: fetch/shaving_6
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: cylinder:0.03:0.18
  xyz:
  - 0.7
  - 0.0
  - 1.05
  rpy:
  - 0.0
  - 0.0
  - 1.746
table:
  type: box
  name: table
  size:
  - 0.57
  - 1.0
  - 1.05
  xyz:
  - 0.865
  - 0.0
  - 0.525
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2301
  xyz:
  - 0.8152
  - 0.1063
  - 1.1651
  rpy:
  - 0.0
  - 0.0
  - 0.5464
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1405
  xyz:
  - 0.6373
  - -0.1351
  - 1.1202
