name: fetch/mustard_1
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: ycb:006_mustard_bottle
  xyz:
  - 0.86
  - 0.0
  - 0.75
  rpy:
  - 0.0
  - 0.0
  - 1.7234
table:
  type: box
  name: table
  size:
  - 0.57
  - 1.0
  - 0.75
  xyz:
  - 1.025
  - 0.0
  - 0.375
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1647
  xyz:
  - 0.8813
  - -0.1723
  - 0.8323
  rpy:
  - 0.0
  - 0.0
  - 0.0053
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.2025
  xyz:
  - 0.9111
  - 0.138
  - 0.8513
