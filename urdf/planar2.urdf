<?xml version='1.0' encoding='utf-8'?>
<robot name="planar2">
  <link name="base_link"/>
  <link name="link0">
    <visual name="pedestal">
      <geometry>
        <cylinder radius="0.1" length="0.1"/>
      </geometry>
      <origin xyz="0.0 0.0 -0.05" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_base"/>
    </visual>
    <collision name="pedestal">
      <geometry>
        <cylinder radius="0.1" length="0.1"/>
      </geometry>
      <origin xyz="0.0 0.0 -0.05" rpy="0.0 -0.0 0.0"/>
    </collision>
  </link>
  <link name="rotor1">
    <visual name="rotor1_hub">
      <geometry>
        <cylinder radius="0.06" length="0.13"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
    <visual name="rotor1_bone1">
      <geometry>
        <cylinder radius="0.04" length="1.0"/>
      </geometry>
      <origin xyz="0.5 0.0 0.0" rpy="-0.0 1.5707963267948966 0.0"/>
      <material name="armkit_link"/>
    </visual>
    <collision name="rotor1_bone1">
      <geometry>
        <cylinder radius="0.04" length="1.0"/>
      </geometry>
      <origin xyz="0.5 0.0 0.0" rpy="-0.0 1.5707963267948966 0.0"/>
    </collision>
  </link>
  <link name="link1"/>
  <link name="rotor2">
    <visual name="rotor2_hub">
      <geometry>
        <cylinder radius="0.06" length="0.13"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
    <visual name="rotor2_bone1">
      <geometry>
        <cylinder radius="0.04" length="1.0"/>
      </geometry>
      <origin xyz="0.5 0.0 0.0" rpy="-0.0 1.5707963267948966 0.0"/>
      <material name="armkit_link"/>
    </visual>
    <collision name="rotor2_bone1">
      <geometry>
        <cylinder radius="0.04" length="1.0"/>
      </geometry>
      <origin xyz="0.5 0.0 0.0" rpy="-0.0 1.5707963267948966 0.0"/>
    </collision>
  </link>
  <link name="link2"/>
  <link name="tool">
    <visual name="tool_tip">
      <geometry>
        <box size="0.06 0.06 0.03"/>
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
    <limit effort="0.0" velocity="0.0" lower="-3.141592653589793" upper="3.141592653589793"/>
  </joint>
  <joint name="link1_fixed" type="fixed">
    <parent link="rotor1"/>
    <child link="link1"/>
    <origin xyz="1.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="rotor2"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="0.0" lower="-3.141592653589793" upper="3.141592653589793"/>
  </joint>
  <joint name="link2_fixed" type="fixed">
    <parent link="rotor2"/>
    <child link="link2"/>
    <origin xyz="1.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
  </joint>
  <joint name="tool_fixed" type="fixed">
    <parent link="link2"/>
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
