name: fetch/mug_2
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: mug
  xyz:
  - 0.85
  - 0.45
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
  - 1.015
  - 0.45
  - 0.375
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2598
  xyz:
  - 0.9876
  - 0.5056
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
  - 0.6834
  - 0.3979
  - 0.8328
