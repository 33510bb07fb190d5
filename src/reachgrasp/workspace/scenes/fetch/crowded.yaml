name: fetch/crowded
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.75
  - 0.1
  - 0.75
  rpy:
  - 0.0
  - 0.0
  - -2.3134
table:
  type: box
  name: table
  size:
  - 0.57
  - 1.0
  - 0.75
  xyz:
  - 0.915
  - 0.1
  - 0.375
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.2653
  xyz:
  - 0.896
  - 0.0753
  - 0.8827
  rpy:
  - 0.0
  - 0.0
  - 0.6504
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1975
  xyz:
  - 0.8441
  - 0.2038
  - 0.8488
- type: box
  name: box2
  size:
  - 0.07
  - 0.07
  - 0.2103
  xyz:
  - 0.8162
  - 0.2755
  - 0.8552
  rpy:
  - 0.0
  - 0.0
  - 0.629
- type: cylinder
  name: can3
  radius: 0.035
  length: 0.2087
  xyz:
  - 0.6278
  - 0.2266
  - 0.8544
- type: box
  name: box4
  size:
  - 0.07
  - 0.07
  - 0.2088
  xyz:
  - 0.6225
  - 0.007
  - 0.8544
  rpy:
  - 0.0
  - 0.0
  - 0.6135
- type: cylinder
  name: can5
  radius: 0.035
  length: 0.1665
  xyz:
  - 0.6838
  - -0.0453
  - 0.8333
