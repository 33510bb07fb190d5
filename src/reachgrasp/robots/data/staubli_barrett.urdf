<?xml version="1.0"?>
<!--
  Staubli TX60L with a Barrett BH8-282 hand on its flange. Arm kinematics from the published
  staubli_experimental joint table; all joint rpy are 0; zero pose points straight up with the
  flange (link_6) at (0, 0.02, 1.295) in base_link (metres, radians). Collision geometry is our
  own primitive approximation (cylinders about 0.10-0.12 m diameter, boxes for the hand). The
  hand's fingers are held open (spread 0, flexion 0) for reachability; the grasp planner uses
  its own articulated hand model. base_link sits on the table top of the walled cell; the
  table and walls are fixtures, declared in the robot registry.
-->
<robot name="staubli_barrett">
  <link name="base_link">
    <collision name="base_body">
      <origin xyz="0 0 0.14" rpy="0 0 0"/>
      <geometry><cylinder radius="0.10" length="0.28"/></geometry>
    </collision>
  </link>

  <link name="link_1">
    <collision name="shoulder_housing">
      <origin xyz="0 0.06 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.07" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/><child link="link_1"/>
    <origin xyz="0 0 0.375" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="100" velocity="2"/>
  </joint>

  <link name="link_2">
    <collision name="upper_arm">
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.26"/></geometry>
    </collision>
  </link>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/><child link="link_2"/>
    <origin xyz="0 0.2175 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.2252947962927703" upper="2.2252947962927703" effort="100" velocity="2"/>
  </joint>

  <link name="link_3">
    <collision name="elbow">
      <origin xyz="0 -0.1 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </collision>
  </link>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/><child link="link_3"/>
    <origin xyz="0 0 0.400" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6616271092913526" upper="2.6616271092913526" effort="100" velocity="2"/>
  </joint>

  <link name="link_4">
    <collision name="forearm">
      <origin xyz="0 0 0.23" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.30"/></geometry>
    </collision>
  </link>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/><child link="link_4"/>
    <origin xyz="0 -0.1975 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.71238898038469" upper="4.71238898038469" effort="100" velocity="2"/>
  </joint>

  <link name="link_5">
    <collision name="wrist">
      <origin xyz="0 0 0.0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.09"/></geometry>
    </collision>
  </link>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/><child link="link_5"/>
    <origin xyz="0 0 0.450" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.1380283336930535" upper="2.3124112315259974" effort="100" velocity="2"/>
  </joint>

  <link name="link_6">
    <collision name="flange">
      <origin xyz="0 0 -0.012" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.024"/></geometry>
    </collision>
  </link>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/><child link="link_6"/>
    <origin xyz="0 0 0.070" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.71238898038469" upper="4.71238898038469" effort="100" velocity="2"/>
  </joint>

  <!-- Barrett BH8-282: palm origin at the mounting face, +z toward the fingers. -->
  <link name="bh_palm_link">
    <collision name="bh_wrist">
      <origin xyz="0 0 0.021" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.042"/></geometry>
    </collision>
    <collision name="bh_palm_body">
      <origin xyz="0 0 0.061" rpy="0 0 0"/>
      <geometry><box size="0.090 0.120 0.038"/></geometry>
    </collision>
  </link>
  <joint name="bh_mount" type="fixed">
    <parent link="link_6"/><child link="bh_palm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="bh_finger_1">
    <collision name="bh_finger_1_body">
      <origin xyz="0 0 0.0625" rpy="0 0 0"/>
      <geometry><box size="0.024 0.019 0.125"/></geometry>
    </collision>
  </link>
  <joint name="bh_finger_1_mount" type="fixed">
    <parent link="bh_palm_link"/><child link="bh_finger_1"/>
    <origin xyz="0.025 0.050 0.0754" rpy="0 0 0"/>
  </joint>
  <link name="bh_finger_2">
    <collision name="bh_finger_2_body">
      <origin xyz="0 0 0.0625" rpy="0 0 0"/>
      <geometry><box size="0.024 0.019 0.125"/></geometry>
    </collision>
  </link>
  <joint name="bh_finger_2_mount" type="fixed">
    <parent link="bh_palm_link"/><child link="bh_finger_2"/>
    <origin xyz="-0.025 0.050 0.0754" rpy="0 0 0"/>
  </joint>
  <link name="bh_finger_3">
    <collision name="bh_finger_3_body">
      <origin xyz="0 0 0.0625" rpy="0 0 0"/>
      <geometry><box size="0.024 0.019 0.125"/></geometry>
    </collision>
  </link>
  <joint name="bh_finger_3_mount" type="fixed">
    <parent link="bh_palm_link"/><child link="bh_finger_3"/>
    <origin xyz="0 -0.050 0.0754" rpy="0 0 0"/>
  </joint>
  <!-- Palm contact face: the grasp planner's Barrett root frame (GraspIt palm frame). -->
  <link name="bh_palm_face"/>
  <joint name="bh_palm_face_joint" type="fixed">
    <parent link="bh_palm_link"/><child link="bh_palm_face"/>
    <origin xyz="0 0 0.080" rpy="0 0 0"/>
  </joint>
  <link name="bh_grasp_frame"/>
  <joint name="bh_grasp_joint" type="fixed">
    <parent link="bh_palm_link"/><child link="bh_grasp_frame"/>
    <origin xyz="0 0 0.120" rpy="0 0 0"/>
  </joint>
</robot>
