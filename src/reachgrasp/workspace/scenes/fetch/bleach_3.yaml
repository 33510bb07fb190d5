name: fetch/bleach_3
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: ycb:021_bleach_cleanser
  xyz:
  - 0.76
  - -0.4
  - 0.75
  rpy:
  - 0.0
  - 0.0
  - -0.5992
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
  - 0.2716
  xyz:
  - 0.8961
  - -0.3524
  - 0.8858
  rpy:
  - 0.0
  - 0.0
  - 0.3488
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1501
  xyz:
  - 0.5966
  - -0.491
  - 0.8251
