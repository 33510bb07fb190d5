name: fetch/mustard_3
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: ycb:006_mustard_bottle
  xyz:
  - 0.76
  - -0.4
  - 0.75
  rpy:
  - 0.0
  - 0.0
  - 1.4834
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
  - 0.2031
  xyz:
  - 0.8706
  - -0.2699
  - 0.8515
  rpy:
  - 0.0
  - 0.0
  - 0.8384
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.214
  xyz:
  - 0.6294
  - -0.4744
  - 0.857
