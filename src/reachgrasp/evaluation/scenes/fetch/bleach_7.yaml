name: fetch/bleach_7
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: ycb:021_bleach_cleanser
  xyz:
  - 0.9
  - 0.3
  - 0.45
  rpy:
  - 0.0
  - 0.0
  - 2.4189
table:
  type: box
  name: table
  size:
  - 0.57
  - 1.0
  - 0.45
  xyz:
  - 1.065
  - 0.3
  - 0.225
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1502
  xyz:
  - 1.0036
  - 0.4028
  - 0.5251
  rpy:
  - 0.0
  - 0.0
  - 1.3314
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.2145
  xyz:
  - 0.7979
  - 0.178
  - 0.5572
