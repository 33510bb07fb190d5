name: fetch/bleach_7
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: ycb:021_bleach_cleanser
  xyz:
  - 0.8
  - 0.25
  - 0.5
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
  - 0.5
  xyz:
  - 0.965
  - 0.25
  - 0.25
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1502
  xyz:
  - 0.9036
  - 0.3528
  - 0.5751
  rpy:
  - 0.0
  - 0.0
  - 1.3314
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.2145
  xyz:
  - 0.6979
  - 0.128
  - 0.6072
