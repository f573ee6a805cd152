<?xml version='1.0' encoding='utf-8'?>
<robot name="cobra600">
  <link name="base_link"/>
  <link name="link0">
    <visual name="pedestal">
      <geometry>
        <cylinder radius="0.069" length="0.069"/>
      </geometry>
      <origin xyz="0.0 0.0 -0.0345" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_base"/>
    </visual>
    <collision name="pedestal">
      <geometry>
        <cylinder radius="0.069" length="0.069"/>
      </geometry>
      <origin xyz="0.0 0.0 -0.0345" rpy="0.0 -0.0 0.0"/>
    </collision>
  </link>
  <link name="rotor1">
    <visual name="rotor1_hub">
      <geometry>
        <cylinder radius="0.0414" length="0.0897"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
    <visual name="rotor1_bone0">
      <geometry>
        <cylinder radius="0.0276" length="0.387"/>
      </geometry>
      <origin xyz="0.0 0.0 0.1935" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_link"/>
    </visual>
    <visual name="rotor1_bone1">
      <geometry>
        <cylinder radius="0.0276" length="0.325"/>
      </geometry>
      <origin xyz="0.1625 0.0 0.387" rpy="-0.0 1.5707963267948966 0.0"/>
      <material name="armkit_link"/>
    </visual>
    <collision name="rotor1_bone0">
      <geometry>
        <cylinder radius="0.0276" length="0.387"/>
      </geometry>
      <origin xyz="0.0 0.0 0.1935" rpy="0.0 -0.0 0.0"/>
    </collision>
    <collision name="rotor1_bone1">
      <geometry>
        <cylinder radius="0.0276" length="0.325"/>
      </geometry>
      <origin xyz="0.1625 0.0 0.387" rpy="-0.0 1.5707963267948966 0.0"/>
    </collision>
  </link>
  <link name="link1"/>
  <link name="rotor2">
    <visual name="rotor2_hub">
      <geometry>
        <cylinder radius="0.0414" length="0.0897"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
    <visual name="rotor2_bone1">
      <geometry>
        <cylinder radius="0.0276" length="0.275"/>
      </geometry>
      <origin xyz="0.1375 0.0 0.0" rpy="-0.0 1.5707963267948966 0.0"/>
      <material name="armkit_link"/>
    </visual>
    <collision name="rotor2_bone1">
      <geometry>
        <cylinder radius="0.0276" length="0.275"/>
      </geometry>
      <origin xyz="0.1375 0.0 0.0" rpy="-0.0 1.5707963267948966 0.0"/>
    </collision>
  </link>
  <link name="link2"/>
  <link name="rotor3">
    <visual name="rotor3_hub">
      <geometry>
        <box size="0.0621 0.0621 0.0897"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
    <visual name="rotor3_boom">
      <geometry>
        <cylinder radius="0.018975" length="0.21"/>
      </geometry>
      <origin xyz="0.0 0.0 -0.105" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_link"/>
    </visual>
    <collision name="rotor3_boom">
      <geometry>
        <cylinder radius="0.018975" length="0.21"/>
      </geometry>
      <origin xyz="0.0 0.0 -0.105" rpy="0.0 -0.0 0.0"/>
    </collision>
  </link>
  <link name="link3"/>
  <link name="rotor4">
    <visual name="rotor4_hub">
      <geometry>
        <cylinder radius="0.0414" length="0.0897"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
  </link>
  <link name="link4"/>
  <link name="tool">
    <visual name="tool_tip">
      <geometry>
        <box size="0.0414 0.0414 0.0207"/>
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
    <limit effort="0.0" velocity="0.0" lower="-0.8726646259971648" upper="0.8726646259971648"/>
  </joint>
  <joint name="link1_fixed" type="fixed">
    <parent link="rotor1"/>
    <child link="link1"/>
    <origin xyz="0.325 0.0 0.387" rpy="0.0 -0.0 0.0"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="rotor2"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="0.0" lower="-1.53588974175501" upper="1.53588974175501"/>
  </joint>
  <joint name="link2_fixed" type="fixed">
    <parent link="rotor2"/>
    <child link="link2"/>
    <origin xyz="0.275 0.0 0.0" rpy="3.141592653589793 -0.0 0.0"/>
  </joint>
  <joint name="joint3" type="prismatic">
    <parent link="link2"/>
    <child link="rotor3"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="0.0" lower="0.0" upper="0.21"/>
  </joint>
  <joint name="link3_fixed" type="fixed">
    <parent link="rotor3"/>
    <child link="link3"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
  </joint>
  <joint name="joint4" type="continuous">
    <parent link="link3"/>
    <child link="rotor4"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="0.0"/>
  </joint>
  <joint name="link4_fixed" type="fixed">
    <parent link="rotor4"/>
    <child link="link4"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
  </joint>
  <joint name="tool_fixed" type="fixed">
    <parent link="link4"/>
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
