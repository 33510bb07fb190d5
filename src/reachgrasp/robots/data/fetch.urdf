<?xml version="1.0"?>
<!--
  Fetch mobile manipulator, kinematics from the published fetch_description joint table
  (base_link frame, metres, radians). Collision geometry is our own primitive approximation
  (boxes and cylinders), written for reachgrasp; no meshes. Base is fixed for reachability.
-->
<robot name="fetch">
  <material name="grey"><color rgba="0.6 0.6 0.6 1"/></material>

  <link name="base_link">
    <collision name="base_body">
      <origin xyz="-0.02 0 0.185" rpy="0 0 0"/>
      <geometry><cylinder radius="0.28" length="0.37"/></geometry>
    </collision>
  </link>

  <link name="torso_fixed_link">
    <collision name="torso_column">
      <origin xyz="-0.07 0 0.15" rpy="0 0 0"/>
      <geometry><box size="0.17 0.30 0.30"/></geometry>
    </collision>
  </link>
  <joint name="torso_fixed_joint" type="fixed">
    <parent link="base_link"/><child link="torso_fixed_link"/>
    <origin xyz="-0.086875 0 0.377425" rpy="0 0 0"/>
  </joint>

  <link name="torso_lift_link">
    <collision name="torso_body">
      <origin xyz="-0.04 0 0.30" rpy="0 0 0"/>
      <geometry><box size="0.20 0.30 0.56"/></geometry>
    </collision>
  </link>
  <joint name="torso_lift_joint" type="prismatic">
    <parent link="base_link"/><child link="torso_lift_link"/>
    <origin xyz="-0.086875 0 0.37743" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.38615" effort="450" velocity="0.1"/>
  </joint>

  <link name="head_pan_link">
    <collision name="head_neck">
      <origin xyz="0.02 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.16 0.20 0.06"/></geometry>
    </collision>
  </link>
  <joint name="head_pan_joint" type="revolute">
    <parent link="torso_lift_link"/><child link="head_pan_link"/>
    <origin xyz="0.053125 0 0.603001" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57" upper="1.57" effort="0.32" velocity="1.57"/>
  </joint>
  <link name="head_tilt_link">
    <collision name="head_body">
      <origin xyz="-0.03 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.16 0.28 0.13"/></geometry>
    </collision>
  </link>
  <joint name="head_tilt_joint" type="revolute">
    <parent link="head_pan_link"/><child link="head_tilt_link"/>
    <origin xyz="0.14253 0 0.057999" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.76" upper="1.45" effort="0.68" velocity="1.57"/>
  </joint>

  <link name="shoulder_pan_link">
    <collision name="shoulder_pan_body">
      <origin xyz="0.03 0 0.035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.09"/></geometry>
    </collision>
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="torso_lift_link"/><child link="shoulder_pan_link"/>
    <origin xyz="0.119525 0 0.34858" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6056" upper="1.6056" effort="33.82" velocity="1.256"/>
  </joint>

  <link name="shoulder_lift_link">
    <collision name="shoulder_lift_body">
      <origin xyz="0.105 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
    </collision>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_pan_link"/><child link="shoulder_lift_link"/>
    <origin xyz="0.117 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.221" upper="1.518" effort="131.76" velocity="1.454"/>
  </joint>

  <link name="upperarm_roll_link">
    <collision name="upperarm_body">
      <origin xyz="0.06 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.055" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="upperarm_roll_joint" type="continuous">
    <parent link="shoulder_lift_link"/><child link="upperarm_roll_link"/>
    <origin xyz="0.219 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="76.94" velocity="1.571"/>
  </joint>

  <link name="elbow_flex_link">
    <collision name="elbow_body">
      <origin xyz="0.10 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.055" length="0.12"/></geometry>
    </collision>
  </link>
  <joint name="elbow_flex_joint" type="revolute">
    <parent link="upperarm_roll_link"/><child link="elbow_flex_link"/>
    <origin xyz="0.133 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.251" upper="2.251" effort="66.18" velocity="1.521"/>
  </joint>

  <link name="forearm_roll_link">
    <collision name="forearm_body">
      <origin xyz="0.06 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05" length="0.07"/></geometry>
    </collision>
  </link>
  <joint name="forearm_roll_joint" type="continuous">
    <parent link="elbow_flex_link"/><child link="forearm_roll_link"/>
    <origin xyz="0.197 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="29.35" velocity="1.571"/>
  </joint>

  <link name="wrist_flex_link">
    <collision name="wrist_flex_body">
      <origin xyz="0.07 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05" length="0.07"/></geometry>
    </collision>
  </link>
  <joint name="wrist_flex_joint" type="revolute">
    <parent link="forearm_roll_link"/><child link="wrist_flex_link"/>
    <origin xyz="0.1245 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.16" upper="2.16" effort="25.7" velocity="2.268"/>
  </joint>

  <link name="wrist_roll_link">
    <collision name="wrist_roll_body">
      <origin xyz="0.035 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.045" length="0.03"/></geometry>
    </collision>
  </link>
  <joint name="wrist_roll_joint" type="continuous">
    <parent link="wrist_flex_link"/><child link="wrist_roll_link"/>
    <origin xyz="0.1385 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="7.36" velocity="2.268"/>
  </joint>

  <link name="gripper_link">
    <collision name="palm">
      <origin xyz="-0.093 0 0" rpy="0 0 0"/>
      <geometry><box size="0.122 0.126 0.080"/></geometry>
    </collision>
  </link>
  <joint name="gripper_axis" type="fixed">
    <parent link="wrist_roll_link"/><child link="gripper_link"/>
    <origin xyz="0.16645 0 0" rpy="0 0 0"/>
  </joint>

  <link name="r_gripper_finger_link">
    <collision name="r_pad">
      <origin xyz="0 -0.008275 0" rpy="0 0 0"/>
      <geometry><box size="0.060 0.0143 0.0264"/></geometry>
    </collision>
  </link>
  <joint name="r_gripper_finger_joint" type="prismatic">
    <parent link="gripper_link"/><child link="r_gripper_finger_link"/>
    <origin xyz="0 0.015425 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.05" effort="60" velocity="0.05"/>
  </joint>
  <link name="l_gripper_finger_link">
    <collision name="l_pad">
      <origin xyz="0 0.008275 0" rpy="0 0 0"/>
      <geometry><box size="0.060 0.0143 0.0264"/></geometry>
    </collision>
  </link>
  <joint name="l_gripper_finger_joint" type="prismatic">
    <parent link="gripper_link"/><child link="l_gripper_finger_link"/>
    <origin xyz="0 -0.015425 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.05" effort="60" velocity="0.05"/>
  </joint>
</robot>
