name: fetch/pringles_0
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.42
  - 0.0
  - 0.75
  rpy:
  - 0.0
  - 0.0
  - -2.2586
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
  - 0.1924
  xyz:
  - 0.2406
  - 0.0454
  - 0.8462
  rpy:
  - 0.0
  - 0.0
  - 0.5298
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1815
  xyz:
  - 0.5799
  - -0.0972
  - 0.8407
