name: fetch/mustard_4
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: ycb:006_mustard_bottle
  xyz:
  - 0.5
  - 0.55
  - 0.55
  rpy:
  - 0.0
  - 0.0
  - 2.6975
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
  - 0.2258
  xyz:
  - 0.582
  - 0.6789
  - 0.6629
  rpy:
  - 0.0
  - 0.0
  - 0.4849
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1962
  xyz:
  - 0.3985
  - 0.4266
  - 0.6481
