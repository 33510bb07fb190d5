name: fetch/pringles_3
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.76
  - -0.4
  - 0.75
  rpy:
  - 0.0
  - 0.0
  - 0.4196
table:
  type: box
  name: table
  size:
  - 0.57
  - 1.0
  - 0.75
  xyz:
  - 0.925
  - -0.4
  - 0.375
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1839
  xyz:
  - 0.8793
  - -0.2766
  - 0.842
  rpy:
  - 0.0
  - 0.0
  - 0.4726
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.2108
  xyz:
  - 0.749
  - -0.5839
  - 0.8554
