name: fetch/bleach_6
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: ycb:021_bleach_cleanser
  xyz:
  - 0.7
  - 0.0
  - 1.05
  rpy:
  - 0.0
  - 0.0
  - -2.2538
table:
  type: box
  name: table
  size:
  - 0.57
  - 1.0
  - 1.05
  xyz:
  - 0.865
  - 0.0
  - 0.525
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1512
  xyz:
  - 0.8093
  - -0.1251
  - 1.1256
  rpy:
  - 0.0
  - 0.0
  - 1.2092
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1602
  xyz:
  - 0.5929
  - 0.1009
  - 1.1301
