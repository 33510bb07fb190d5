name: fetch/shaving_4
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: cylinder:0.03:0.18
  xyz:
  - 0.5
  - 0.55
  - 0.55
  rpy:
  - 0.0
  - 0.0
  - -0.5081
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
  - 0.1856
  xyz:
  - 0.6206
  - 0.6656
  - 0.6428
  rpy:
  - 0.0
  - 0.0
  - 0.8577
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1986
  xyz:
  - 0.3218
  - 0.5054
  - 0.6493
