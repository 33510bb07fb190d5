name: fetch/mustard_2
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: ycb:006_mustard_bottle
  xyz:
  - 0.76
  - 0.4
  - 0.75
  rpy:
  - 0.0
  - 0.0
  - 2.7496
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
  - 0.1994
  xyz:
  - 0.8633
  - 0.5475
  - 0.8497
  rpy:
  - 0.0
  - 0.0
  - 0.6354
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.2052
  xyz:
  - 0.7239
  - 0.2515
  - 0.8526
