name: fetch/pringles_7
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.9
  - 0.3
  - 0.45
  rpy:
  - 0.0
  - 0.0
  - 2.8535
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
  - 0.1676
  xyz:
  - 0.8218
  - 0.1296
  - 0.5338
  rpy:
  - 0.0
  - 0.0
  - 1.1461
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1878
  xyz:
  - 0.861
  - 0.4826
  - 0.5439
