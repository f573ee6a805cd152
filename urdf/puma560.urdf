<?xml version='1.0' encoding='utf-8'?>
<robot name="puma560">
  <link name="base_link"/>
  <link name="link0">
    <visual name="pedestal">
      <geometry>
        <cylinder radius="0.0724" length="0.0724"/>
      </geometry>
      <origin xyz="0.0 0.0 -0.0362" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_base"/>
    </visual>
    <collision name="pedestal">
      <geometry>
        <cylinder radius="0.0724" length="0.0724"/>
      </geometry>
      <origin xyz="0.0 0.0 -0.0362" rpy="0.0 -0.0 0.0"/>
    </collision>
  </link>
  <link name="rotor1">
    <visual name="rotor1_hub">
      <geometry>
        <cylinder radius="0.04344" length="0.09412"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <mass value="0.0"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.35" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <link name="rotor2">
    <visual name="rotor2_hub">
      <geometry>
        <cylinder radius="0.04344" length="0.09412"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
    <visual name="rotor2_bone1">
      <geometry>
        <cylinder radius="0.02896" length="0.4318"/>
      </geometry>
      <origin xyz="0.2159 0.0 0.0" rpy="-0.0 1.5707963267948966 0.0"/>
      <material name="armkit_link"/>
    </visual>
    <collision name="rotor2_bone1">
      <geometry>
        <cylinder radius="0.02896" length="0.4318"/>
      </geometry>
      <origin xyz="0.2159 0.0 0.0" rpy="-0.0 1.5707963267948966 0.0"/>
    </collision>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="-0.3638 0.006 0.2275" rpy="0.0 -0.0 0.0"/>
      <mass value="17.4"/>
      <inertia ixx="0.13" ixy="0.0" ixz="0.0" iyy="0.524" iyz="0.0" izz="0.539"/>
    </inertial>
  </link>
  <link name="rotor3">
    <visual name="rotor3_hub">
      <geometry>
        <cylinder radius="0.04344" length="0.09412"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
    <visual name="rotor3_bone0">
      <geometry>
        <cylinder radius="0.02896" length="0.15005"/>
      </geometry>
      <origin xyz="0.0 0.0 0.075025" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_link"/>
    </visual>
    <visual name="rotor3_bone1">
      <geometry>
        <cylinder radius="0.02896" length="0.0203"/>
      </geometry>
      <origin xyz="0.01015 0.0 0.15005" rpy="-0.0 1.5707963267948966 0.0"/>
      <material name="armkit_link"/>
    </visual>
    <collision name="rotor3_bone0">
      <geometry>
        <cylinder radius="0.02896" length="0.15005"/>
      </geometry>
      <origin xyz="0.0 0.0 0.075025" rpy="0.0 -0.0 0.0"/>
    </collision>
    <collision name="rotor3_bone1">
      <geometry>
        <cylinder radius="0.02896" length="0.0203"/>
      </geometry>
      <origin xyz="0.01015 0.0 0.15005" rpy="-0.0 1.5707963267948966 0.0"/>
    </collision>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="-0.0203 -0.0141 0.07" rpy="0.0 -0.0 0.0"/>
      <mass value="4.8"/>
      <inertia ixx="0.066" ixy="0.0" ixz="0.0" iyy="0.086" iyz="0.0" izz="0.0125"/>
    </inertial>
  </link>
  <link name="rotor4">
    <visual name="rotor4_hub">
      <geometry>
        <cylinder radius="0.04344" length="0.09412"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
    <visual name="rotor4_bone0">
      <geometry>
        <cylinder radius="0.02896" length="0.4318"/>
      </geometry>
      <origin xyz="0.0 0.0 0.2159" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_link"/>
    </visual>
    <collision name="rotor4_bone0">
      <geometry>
        <cylinder radius="0.02896" length="0.4318"/>
      </geometry>
      <origin xyz="0.0 0.0 0.2159" rpy="0.0 -0.0 0.0"/>
    </collision>
  </link>
  <link name="link4">
    <inertial>
      <origin xyz="0.0 0.019 0.0" rpy="0.0 -0.0 0.0"/>
      <mass value="0.82"/>
      <inertia ixx="0.0018" ixy="0.0" ixz="0.0" iyy="0.0013" iyz="0.0" izz="0.0018"/>
    </inertial>
  </link>
  <link name="rotor5">
    <visual name="rotor5_hub">
      <geometry>
        <cylinder radius="0.04344" length="0.09412"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
  </link>
  <link name="link5">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <mass value="0.34"/>
      <inertia ixx="0.0003" ixy="0.0" ixz="0.0" iyy="0.0004" iyz="0.0" izz="0.0003"/>
    </inertial>
  </link>
  <link name="rotor6">
    <visual name="rotor6_hub">
      <geometry>
        <cylinder radius="0.04344" length="0.09412"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
  </link>
  <link name="link6">
    <inertial>
      <origin xyz="0.0 0.0 0.032" rpy="0.0 -0.0 0.0"/>
      <mass value="0.09"/>
      <inertia ixx="0.00015" ixy="0.0" ixz="0.0" iyy="0.00015" iyz="0.0" izz="4e-05"/>
    </inertial>
  </link>
  <link name="tool">
    <visual name="tool_tip">
      <geometry>
        <box size="0.04344 0.04344 0.02172"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_tool"/>
    </visual>
  </link>
  <joint name="base_fixed" type="fixed">
    <parent link="base_link"/>
    <child link="link0"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
  </joint>
  <joint name="joint1" type="revolute">
    <parent link="link0"/>
    <child link="rotor1"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="0.0" lower="-2.792526803190927" upper="2.792526803190927"/>
  </joint>
  <joint name="link1_fixed" type="fixed">
    <parent link="rotor1"/>
    <child link="link1"/>
    <origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="rotor2"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="0.0" lower="-1.9198621771937625" upper="1.9198621771937625"/>
  </joint>
  <joint name="link2_fixed" type="fixed">
    <parent link="rotor2"/>
    <child link="link2"/>
    <origin xyz="0.4318 0.0 0.0" rpy="0.0 -0.0 0.0"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="rotor3"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="0.0" lower="-2.356194490192345" upper="2.356194490192345"/>
  </joint>
  <joint name="link3_fixed" type="fixed">
    <parent link="rotor3"/>
    <child link="link3"/>
    <origin xyz="0.0203 0.0 0.15005" rpy="-1.5707963267948966 -0.0 0.0"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="rotor4"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="0.0" lower="-4.642575810304916" upper="4.642575810304916"/>
  </joint>
  <joint name="link4_fixed" type="fixed">
    <parent link="rotor4"/>
    <child link="link4"/>
    <origin xyz="0.0 0.0 0.4318" rpy="1.5707963267948966 -0.0 0.0"/>
  </joint>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="rotor5"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="0.0" lower="-1.7453292519943295" upper="1.7453292519943295"/>
  </joint>
  <joint name="link5_fixed" type="fixed">
    <parent link="rotor5"/>
    <child link="link5"/>
    <origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 -0.0 0.0"/>
  </joint>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="rotor6"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="0.0" lower="-4.642575810304916" upper="4.642575810304916"/>
  </joint>
  <joint name="link6_fixed" type="fixed">
    <parent link="rotor6"/>
    <child link="link6"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
  </joint>
  <joint name="tool_fixed" type="fixed">
    <parent link="link6"/>
    <child link="tool"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
  </joint>
  <material name="armkit_link">
    <color rgba="0.62 0.66 0.72 1.0"/>
  </material>
  <material name="armkit_joint">
    <color rgba="0.95 0.55 0.15 1.0"/>
  </material>
  <material name="armkit_tool">
    <color rgba="0.25 0.55 0.85 1.0"/>
  </material>
  <material name="armkit_base">
    <color rgba="0.35 0.35 0.38 1.0"/>
  </material>
</robot>
