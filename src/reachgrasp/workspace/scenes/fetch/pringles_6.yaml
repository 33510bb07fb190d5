name: fetch/pringles_6
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.7
  - 0.0
  - 1.05
  rpy:
  - 0.0
  - 0.0
  - -0.0148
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
  - 0.2183
  xyz:
  - 0.8538
  - 0.0522
  - 1.1592
  rpy:
  - 0.0
  - 0.0
  - 0.8853
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1388
  xyz:
  - 0.543
  - -0.0758
  - 1.1194
