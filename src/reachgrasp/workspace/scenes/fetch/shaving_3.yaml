name: fetch/shaving_3
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: cylinder:0.03:0.18
  xyz:
  - 0.76
  - -0.4
  - 0.75
  rpy:
  - 0.0
  - 0.0
  - -1.4515
table:
  type: box
  name: table
  size:
  - 0.57
  - 1.0
  - 0.75
  xyz:
  - 0.925
  - -0.4
  - 0.375
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2161
  xyz:
  - 0.7
  - -0.2663
  - 0.8581
  rpy:
  - 0.0
  - 0.0
  - 0.956
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.2193
  xyz:
  - 0.799
  - -0.5543
  - 0.8596
