name: fetch/shaving_8
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: cylinder:0.03:0.18
  xyz:
  - 0.42
  - -0.3
  - 0.95
  rpy:
  - 0.0
  - 0.0
  - 2.0877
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
  - 0.1808
  xyz:
  - 0.2639
  - -0.4015
  - 1.0404
  rpy:
  - 0.0
  - 0.0
  - 0.0779
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1568
  xyz:
  - 0.5357
  - -0.1982
  - 1.0284
