name: fetch/pringles_7
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.8
  - 0.25
  - 0.5
  rpy:
  - 0.0
  - 0.0
  - 2.8535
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
  - 0.1676
  xyz:
  - 0.7218
  - 0.0796
  - 0.5838
  rpy:
  - 0.0
  - 0.0
  - 1.1461
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1878
  xyz:
  - 0.761
  - 0.4326
  - 0.5939
