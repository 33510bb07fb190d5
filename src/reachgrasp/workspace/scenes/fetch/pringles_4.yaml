name: fetch/pringles_4
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.5
  - 0.55
  - 0.55
  rpy:
  - 0.0
  - 0.0
  - -1.3012
table:
  type: box
  name: table
  size:
  - 0.57
  - 1.0
  - 0.55
  xyz:
  - 0.665
  - 0.55
  - 0.275
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1682
  xyz:
  - 0.5437
  - 0.3791
  - 0.6341
  rpy:
  - 0.0
  - 0.0
  - 1.202
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.2118
  xyz:
  - 0.4671
  - 0.7199
  - 0.6559
