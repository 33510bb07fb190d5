name: fetch/pringles_5
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.5
  - -0.55
  - 0.55
  rpy:
  - 0.0
  - 0.0
  - 2.6661
table:
  type: box
  name: table
  size:
  - 0.57
  - 1.0
  - 0.55
  xyz:
  - 0.665
  - -0.55
  - 0.275
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2572
  xyz:
  - 0.6675
  - -0.5959
  - 0.6786
  rpy:
  - 0.0
  - 0.0
  - 0.4259
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1286
  xyz:
  - 0.3261
  - -0.5129
  - 0.6143
