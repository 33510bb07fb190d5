name: fetch/shaving_7
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: cylinder:0.03:0.18
  xyz:
  - 0.8
  - 0.25
  - 0.5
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
  - 0.5
  xyz:
  - 0.965
  - 0.25
  - 0.25
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.273
  xyz:
  - 0.6827
  - 0.3309
  - 0.6365
  rpy:
  - 0.0
  - 0.0
  - 0.6665
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1255
  xyz:
  - 0.9498
  - 0.2251
  - 0.5627
