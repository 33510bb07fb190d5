# A room for base placement (world frame): the fetch/mustard_0 table and objects moved to
# x = 1 m, y = 1 m, a wall behind the table and a chair beside it. The base may stand
# anywhere in the region, any yaw. See docs/base-placement.md.
name: room/mustard
robot: fetch
reachability: fetch-paper
hand: fetch_gripper
frame: world
base:
  region: {x: [-1.0, 2.5], y: [-1.0, 2.5]}
  yaw: free
object: {spec: "ycb:006_mustard_bottle", xyz: [1.42, 1.0, 0.75], rpy: [0, 0, -0.0756]}
table: {type: box, name: table, size: [0.57, 1.0, 0.75], xyz: [1.585, 1.0, 0.375]}
obstacles:
  - {type: box, name: box0, size: [0.07, 0.07, 0.1738], xyz: [1.437, 1.146, 0.8369],
     rpy: [0, 0, 1.4325]}
  - {type: cylinder, name: can1, radius: 0.035, length: 0.1454, xyz: [1.4113, 0.8294, 0.8227]}
  - {type: box, name: wall_e, size: [0.1, 4.0, 1.0], xyz: [2.6, 1.0, 0.5]}
  - {type: box, name: chair, size: [0.45, 0.45, 0.9], xyz: [1.585, 1.8, 0.45]}
