name: fetch/mustard_5
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: ycb:006_mustard_bottle
  xyz:
  - 0.5
  - -0.55
  - 0.55
  rpy:
  - 0.0
  - 0.0
  - 2.3171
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
  - 0.2238
  xyz:
  - 0.4007
  - -0.445
  - 0.6619
  rpy:
  - 0.0
  - 0.0
  - 1.1055
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1209
  xyz:
  - 0.5147
  - -0.7384
  - 0.6105
