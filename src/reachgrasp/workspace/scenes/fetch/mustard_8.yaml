name: fetch/mustard_8
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: ycb:006_mustard_bottle
  xyz:
  - 0.42
  - -0.3
  - 0.95
  rpy:
  - 0.0
  - 0.0
  - 2.7167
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
  - 0.2428
  xyz:
  - 0.3054
  - -0.3884
  - 1.0714
  rpy:
  - 0.0
  - 0.0
  - 1.3636
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1565
  xyz:
  - 0.6044
  - -0.2907
  - 1.0283
