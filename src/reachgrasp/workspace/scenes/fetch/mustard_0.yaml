name: fetch/mustard_0
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: ycb:006_mustard_bottle
  xyz:
  - 0.42
  - 0.0
  - 0.75
  rpy:
  - 0.0
  - 0.0
  - -0.0756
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
  - 0.1738
  xyz:
  - 0.437
  - 0.146
  - 0.8369
  rpy:
  - 0.0
  - 0.0
  - 1.4325
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1454
  xyz:
  - 0.4113
  - -0.1706
  - 0.8227
