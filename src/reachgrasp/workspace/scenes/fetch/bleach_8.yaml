name: fetch/bleach_8
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: ycb:021_bleach_cleanser
  xyz:
  - 0.42
  - -0.3
  - 0.95
  rpy:
  - 0.0
  - 0.0
  - 2.4819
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
  - 0.2351
  xyz:
  - 0.6017
  - -0.306
  - 1.0676
  rpy:
  - 0.0
  - 0.0
  - 0.5659
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.2137
  xyz:
  - 0.2487
  - -0.2899
  - 1.0569
