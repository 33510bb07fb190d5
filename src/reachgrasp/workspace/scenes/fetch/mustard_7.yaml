name: fetch/mustard_7
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: ycb:006_mustard_bottle
  xyz:
  - 0.8
  - 0.25
  - 0.5
  rpy:
  - 0.0
  - 0.0
  - -1.2108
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
  - 0.1746
  xyz:
  - 0.7559
  - 0.4047
  - 0.5873
  rpy:
  - 0.0
  - 0.0
  - 1.1236
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1251
  xyz:
  - 0.7806
  - 0.0993
  - 0.5625
