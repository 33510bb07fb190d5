name: fetch/shaving_2
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: cylinder:0.03:0.18
  xyz:
  - 0.76
  - 0.4
  - 0.75
  rpy:
  - 0.0
  - 0.0
  - 0.2227
table:
  type: box
  name: table
  size:
  - 0.57
  - 1.0
  - 0.75
  xyz:
  - 0.925
  - 0.4
  - 0.375
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2598
  xyz:
  - 0.8976
  - 0.4556
  - 0.8799
  rpy:
  - 0.0
  - 0.0
  - 0.5496
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1656
  xyz:
  - 0.5934
  - 0.3479
  - 0.8328
