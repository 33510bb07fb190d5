name: fetch/pringles_8
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.42
  - -0.3
  - 0.95
  rpy:
  - 0.0
  - 0.0
  - 2.5775
table:
  type: box
  name: table
  size:
  - 0.57
  - 1.0
  - 0.95
  xyz:
  - 0.585
  - -0.3
  - 0.475
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2506
  xyz:
  - 0.4057
  - -0.4444
  - 1.0753
  rpy:
  - 0.0
  - 0.0
  - 0.3209
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1847
  xyz:
  - 0.452
  - -0.145
  - 1.0423
