# Fetch mobile manipulator, written from the published kinematic facts with primitive
# collision geometry (see reachgrasp/robots/data/fetch.urdf). Metres, radians.
format: reachgrasp-robot
version: 1
name: fetch
description: Fetch mobile manipulator (torso + 7-DOF arm, parallel gripper)
urdf: fetch.urdf
srdf: fetch.srdf
base: base_link
reach_link: wrist_roll_link
tool: gripper_link
hand: {name: fetch_gripper, link: gripper_link}
defaults: {r_gripper_finger_joint: 0.05, l_gripper_finger_joint: 0.05}   # fingers held open
fixtures:
  - {type: box, name: floor, size: [6.0, 6.0, 0.1], xyz: [0.0, 0.0, -0.05]}
grid: fetch-paper
# base_link moves on the floor, turning about z; its disc covers the base cylinder (r 0.28 m,
# 2 cm behind the origin)
mobile: {plane: xy, yaw: z, footprint: 0.30}
# arm raised beside the body, clear of any table in front (fetch_ros "disco" pose)
ready: {torso_lift_joint: 0.2, shoulder_pan_joint: 1.32, shoulder_lift_joint: 0.7,
        upperarm_roll_joint: 0.0, elbow_flex_joint: -2.0, forearm_roll_joint: 0.0,
        wrist_flex_joint: -0.57, wrist_roll_joint: 0.0}
