name: fetch/shaving_5
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: cylinder:0.03:0.18
  xyz:
  - 0.5
  - -0.55
  - 0.55
  rpy:
  - 0.0
  - 0.0
  - -1.1421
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
  - 0.2797
  xyz:
  - 0.5389
  - -0.4097
  - 0.6898
  rpy:
  - 0.0
  - 0.0
  - 0.7768
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1948
  xyz:
  - 0.4363
  - -0.7254
  - 0.6474
