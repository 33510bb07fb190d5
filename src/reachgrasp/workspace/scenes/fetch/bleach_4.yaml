name: fetch/bleach_4
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
object:
  spec: ycb:021_bleach_cleanser
  xyz:
  - 0.5
  - 0.55
  - 0.55
  rpy:
  - 0.0
  - 0.0
  - -2.7109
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
  - 0.2271
  xyz:
  - 0.6212
  - 0.6866
  - 0.6636
  rpy:
  - 0.0
  - 0.0
  - 1.0268
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.2075
  xyz:
  - 0.4459
  - 0.4052
  - 0.6537
