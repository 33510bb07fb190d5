name: fetch/bleach_2
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: ycb:021_bleach_cleanser
  xyz:
  - 0.76
  - 0.4
  - 0.75
  rpy:
  - 0.0
  - 0.0
  - -2.6031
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
  - 0.1854
  xyz:
  - 0.6617
  - 0.2567
  - 0.8427
  rpy:
  - 0.0
  - 0.0
  - 0.7224
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1552
  xyz:
  - 0.8534
  - 0.5071
  - 0.8276
