name: fetch/mustard_7
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: ycb:006_mustard_bottle
  xyz:
  - 0.9
  - 0.3
  - 0.45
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
  - 0.1746
  xyz:
  - 0.8559
  - 0.4547
  - 0.5373
  rpy:
  - 0.0
  - 0.0
  - 1.1236
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1251
  xyz:
  - 0.8806
  - 0.1493
  - 0.5125
