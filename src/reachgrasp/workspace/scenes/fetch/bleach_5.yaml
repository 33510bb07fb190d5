name: fetch/bleach_5
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: ycb:021_bleach_cleanser
  xyz:
  - 0.5
  - -0.55
  - 0.55
  rpy:
  - 0.0
  - 0.0
  - -0.5929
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
  - 0.2473
  xyz:
  - 0.64
  - -0.5155
  - 0.6737
  rpy:
  - 0.0
  - 0.0
  - 0.2661
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.2008
  xyz:
  - 0.3349
  - -0.4801
  - 0.6504
