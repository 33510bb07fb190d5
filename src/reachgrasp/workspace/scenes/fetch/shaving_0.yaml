name: fetch/shaving_0
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: cylinder:0.03:0.18
  xyz:
  - 0.42
  - 0.0
  - 0.75
  rpy:
  - 0.0
  - 0.0
  - -1.7359
table:
  type: box
  name: table
  size:
  - 0.57
  - 1.0
  - 0.75
  xyz:
  - 0.585
  - 0.0
  - 0.375
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2072
  xyz:
  - 0.3372
  - -0.1219
  - 0.8536
  rpy:
  - 0.0
  - 0.0
  - 0.0867
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1314
  xyz:
  - 0.475
  - 0.1491
  - 0.8157
