name: fetch/bleach_0
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: ycb:021_bleach_cleanser
  xyz:
  - 0.42
  - 0.0
  - 0.75
  rpy:
  - 0.0
  - 0.0
  - -2.9921
table:
  type: box
  name: table
  size:
  - 0.57
  - 1.0
  - 0.75
  xyz:
  - 0.585
  - 0.0
  - 0.375
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1762
  xyz:
  - 0.5945
  - -0.0009
  - 0.8381
  rpy:
  - 0.0
  - 0.0
  - 1.4298
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1663
  xyz:
  - 0.265
  - 0.0141
  - 0.8332
