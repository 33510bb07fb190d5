name: fetch/mustard_6
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: ycb:006_mustard_bottle
  xyz:
  - 0.7
  - 0.0
  - 1.05
  rpy:
  - 0.0
  - 0.0
  - -1.0694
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
  - 0.2759
  xyz:
  - 0.5608
  - -0.1164
  - 1.188
  rpy:
  - 0.0
  - 0.0
  - 1.056
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1633
  xyz:
  - 0.8161
  - 0.0821
  - 1.1316
