<?xml version="1.0"?>
<!-- Regrasp's bundled mobile manipulator: a rectangular base moving in the plane (x, y, yaw:
     a planar joint from the world) carrying the bundled 6-DoF arm (UR5 kinematic
     parameters) 0.30 m above the floor. 9 DoF. Authored for Regrasp. -->
<robot name="regrasp_mobile_arm">
  <link name="world"/>
  <joint name="base_joint" type="planar">
    <parent link="world"/><child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="base_link">
    <visual><origin xyz="0 0 0.152"/><geometry><box size="0.50 0.40 0.30"/></geometry><material name="base_grey"/></visual>
    <collision><origin xyz="0 0 0.152"/><geometry><box size="0.50 0.40 0.30"/></geometry></collision>
  </link>
  <joint name="arm_mount_joint" type="fixed">
    <parent link="base_link"/><child link="arm_base_link"/><origin xyz="0.12 0 0.302" rpy="0 0 0"/>
  </joint>

  <material name="base_grey"><color rgba="0.35 0.37 0.40 1"/></material>
  <material name="arm_blue"><color rgba="0.32 0.55 0.85 1"/></material>
  <material name="joint_grey"><color rgba="0.55 0.57 0.60 1"/></material>
  <material name="gripper_dark"><color rgba="0.20 0.20 0.22 1"/></material>

  <link name="arm_base_link">
    <visual><origin xyz="0 0 0.0175"/><geometry><cylinder radius="0.075" length="0.035"/></geometry><material name="base_grey"/></visual>
    <collision><origin xyz="0 0 0.0175"/><geometry><cylinder radius="0.075" length="0.035"/></geometry></collision>
  </link>

  <joint name="shoulder_pan_joint" type="continuous">
    <parent link="arm_base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.089159" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit effort="150" velocity="3.15"/>
  </joint>
  <link name="shoulder_link">
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry><material name="joint_grey"/></visual>
    <collision><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
  </link>

  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" effort="150" velocity="3.15"/>
  </joint>
  <link name="upper_arm_link">
    <visual><origin xyz="0 0 0.11"/><geometry><cylinder radius="0.05" length="0.10"/></geometry><material name="joint_grey"/></visual>
    <visual><origin xyz="-0.2125 0 0.136" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.33"/></geometry><material name="arm_blue"/></visual>
    <visual><origin xyz="-0.425 0 0.085"/><geometry><cylinder radius="0.05" length="0.14"/></geometry><material name="joint_grey"/></visual>
    <collision><origin xyz="0 0 0.11"/><geometry><cylinder radius="0.05" length="0.10"/></geometry></collision>
    <collision><origin xyz="-0.2125 0 0.136" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.33"/></geometry></collision>
    <collision><origin xyz="-0.425 0 0.085"/><geometry><cylinder radius="0.05" length="0.14"/></geometry></collision>
  </link>

  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" effort="150" velocity="3.15"/>
  </joint>
  <link name="forearm_link">
    <visual><origin xyz="-0.2 0 0.016" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.038" length="0.30"/></geometry><material name="arm_blue"/></visual>
    <collision><origin xyz="-0.2 0 0.016" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.038" length="0.30"/></geometry></collision>
  </link>

  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0.10915" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_1_link">
    <visual><origin xyz="0 0 -0.035"/><geometry><cylinder radius="0.042" length="0.12"/></geometry><material name="joint_grey"/></visual>
    <collision><origin xyz="0 0 -0.035"/><geometry><cylinder radius="0.042" length="0.12"/></geometry></collision>
  </link>

  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0 -0.09465 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_2_link">
    <visual><origin xyz="0 0 -0.035"/><geometry><cylinder radius="0.042" length="0.11"/></geometry><material name="joint_grey"/></visual>
    <collision><origin xyz="0 0 -0.035"/><geometry><cylinder radius="0.042" length="0.11"/></geometry></collision>
  </link>

  <joint name="wrist_3_joint" type="continuous">
    <parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <origin xyz="0 0.0823 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_3_link">
    <visual><origin xyz="0 0 -0.025"/><geometry><cylinder radius="0.04" length="0.05"/></geometry><material name="joint_grey"/></visual>
    <collision><origin xyz="0 0 -0.025"/><geometry><cylinder radius="0.04" length="0.05"/></geometry></collision>
  </link>

  <joint name="flange_joint" type="fixed">
    <parent link="wrist_3_link"/><child link="tool0"/><origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>

  <!-- Parallel gripper, open: the fingers leave a 0.05 m gap across the tool's y axis. -->
  <joint name="palm_joint" type="fixed">
    <parent link="tool0"/><child link="gripper_palm"/><origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="gripper_palm">
    <visual><origin xyz="0 0 0.02"/><geometry><box size="0.06 0.13 0.04"/></geometry><material name="gripper_dark"/></visual>
    <collision><origin xyz="0 0 0.02"/><geometry><box size="0.06 0.13 0.04"/></geometry></collision>
  </link>
  <joint name="left_finger_joint" type="fixed">
    <parent link="gripper_palm"/><child link="left_finger"/><origin xyz="0 0.0325 0.071" rpy="0 0 0"/>
  </joint>
  <link name="left_finger">
    <visual><geometry><box size="0.02 0.015 0.062"/></geometry><material name="gripper_dark"/></visual>
    <collision><geometry><box size="0.02 0.015 0.062"/></geometry></collision>
  </link>
  <joint name="right_finger_joint" type="fixed">
    <parent link="gripper_palm"/><child link="right_finger"/><origin xyz="0 -0.0325 0.071" rpy="0 0 0"/>
  </joint>
  <link name="right_finger">
    <visual><geometry><box size="0.02 0.015 0.062"/></geometry><material name="gripper_dark"/></visual>
    <collision><geometry><box size="0.02 0.015 0.062"/></geometry></collision>
  </link>
  <joint name="tcp_joint" type="fixed">
    <parent link="tool0"/><child link="tcp"/><origin xyz="0 0 0.09" rpy="0 0 0"/>
  </joint>
  <link name="tcp"/>
</robot>
