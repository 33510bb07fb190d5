name: fetch/pringles_1
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.86
  - 0.0
  - 0.75
  rpy:
  - 0.0
  - 0.0
  - -0.3032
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
  - 0.1758
  xyz:
  - 0.8698
  - -0.1566
  - 0.8379
  rpy:
  - 0.0
  - 0.0
  - 0.3469
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.2062
  xyz:
  - 0.8828
  - 0.1562
  - 0.8531
