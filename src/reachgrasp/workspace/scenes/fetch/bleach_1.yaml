name: fetch/bleach_1
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: ycb:021_bleach_cleanser
  xyz:
  - 0.86
  - 0.0
  - 0.75
  rpy:
  - 0.0
  - 0.0
  - 1.9154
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
  - 0.2544
  xyz:
  - 0.7271
  - -0.1201
  - 0.8772
  rpy:
  - 0.0
  - 0.0
  - 0.8556
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1431
  xyz:
  - 0.9897
  - 0.078
  - 0.8215
