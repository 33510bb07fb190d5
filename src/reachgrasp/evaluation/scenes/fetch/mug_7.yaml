name: fetch/mug_7
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: mug
  xyz:
  - 0.9
  - 0.3
  - 0.45
  rpy:
  - 0.0
  - 0.0
  - 1.0546
table:
  type: box
  name: table
  size:
  - 0.57
  - 1.0
  - 0.45
  xyz:
  - 1.065
  - 0.3
  - 0.225
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.273
  xyz:
  - 0.7827
  - 0.3809
  - 0.5865
  rpy:
  - 0.0
  - 0.0
  - 0.6665
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1255
  xyz:
  - 1.0498
  - 0.2751
  - 0.5127
