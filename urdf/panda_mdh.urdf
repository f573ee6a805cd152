<?xml version='1.0' encoding='utf-8'?>
<robot name="panda_mdh">
  <link name="base_link"/>
  <link name="link0">
    <visual name="pedestal">
      <geometry>
        <cylinder radius="0.0976" length="0.0976"/>
      </geometry>
      <origin xyz="0.0 0.0 -0.0488" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_base"/>
    </visual>
    <collision name="pedestal">
      <geometry>
        <cylinder radius="0.0976" length="0.0976"/>
      </geometry>
      <origin xyz="0.0 0.0 -0.0488" rpy="0.0 -0.0 0.0"/>
    </collision>
  </link>
  <link name="link1">
    <visual name="link1_hub">
      <geometry>
        <cylinder radius="0.05856" length="0.12688"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
  </link>
  <link name="link2">
    <visual name="link2_hub">
      <geometry>
        <cylinder radius="0.05856" length="0.12688"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
    <visual name="link2_bone1">
      <geometry>
        <cylinder radius="0.03904" length="0.316"/>
      </geometry>
      <origin xyz="0.0 -0.158 1.934941942652818e-17" rpy="1.5707963267948966 -0.0 0.0"/>
      <material name="armkit_link"/>
    </visual>
    <collision name="link2_bone1">
      <geometry>
        <cylinder radius="0.03904" length="0.316"/>
      </geometry>
      <origin xyz="0.0 -0.158 1.934941942652818e-17" rpy="1.5707963267948966 -0.0 0.0"/>
    </collision>
  </link>
  <link name="link3">
    <visual name="link3_hub">
      <geometry>
        <cylinder radius="0.05856" length="0.12688"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
    <visual name="link3_bone1">
      <geometry>
        <cylinder radius="0.03904" length="0.0825"/>
      </geometry>
      <origin xyz="0.04125 0.0 0.0" rpy="-0.0 1.5707963267948966 0.0"/>
      <material name="armkit_link"/>
    </visual>
    <collision name="link3_bone1">
      <geometry>
        <cylinder radius="0.03904" length="0.0825"/>
      </geometry>
      <origin xyz="0.04125 0.0 0.0" rpy="-0.0 1.5707963267948966 0.0"/>
    </collision>
  </link>
  <link name="link4">
    <visual name="link4_hub">
      <geometry>
        <cylinder radius="0.05856" length="0.12688"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
    <visual name="link4_bone1">
      <geometry>
        <cylinder radius="0.03904" length="0.39276233271534583"/>
      </geometry>
      <origin xyz="-0.04125 0.192 2.3513218543629182e-17" rpy="-1.5707963267948968 -0.21162680876562978 0.21162680876562984"/>
      <material name="armkit_link"/>
    </visual>
    <collision name="link4_bone1">
      <geometry>
        <cylinder radius="0.03904" length="0.39276233271534583"/>
      </geometry>
      <origin xyz="-0.04125 0.192 2.3513218543629182e-17" rpy="-1.5707963267948968 -0.21162680876562978 0.21162680876562984"/>
    </collision>
  </link>
  <link name="link5">
    <visual name="link5_hub">
      <geometry>
        <cylinder radius="0.05856" length="0.12688"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
  </link>
  <link name="link6">
    <visual name="link6_hub">
      <geometry>
        <cylinder radius="0.05856" length="0.12688"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
    <visual name="link6_bone1">
      <geometry>
        <cylinder radius="0.03904" length="0.088"/>
      </geometry>
      <origin xyz="0.044 0.0 0.0" rpy="-0.0 1.5707963267948966 0.0"/>
      <material name="armkit_link"/>
    </visual>
    <collision name="link6_bone1">
      <geometry>
        <cylinder radius="0.03904" length="0.088"/>
      </geometry>
      <origin xyz="0.044 0.0 0.0" rpy="-0.0 1.5707963267948966 0.0"/>
    </collision>
  </link>
  <link name="link7">
    <visual name="link7_hub">
      <geometry>
        <cylinder radius="0.05856" length="0.12688"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
    <visual name="link7_bone0">
      <geometry>
        <cylinder radius="0.03904" length="0.107"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0535" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_link"/>
    </visual>
    <collision name="link7_bone0">
      <geometry>
        <cylinder radius="0.03904" length="0.107"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0535" rpy="0.0 -0.0 0.0"/>
    </collision>
  </link>
  <link name="tool">
    <visual name="tool_tip">
      <geometry>
        <box size="0.05856 0.05856 0.02928"/>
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
    <child link="link1"/>
    <origin xyz="0.0 0.0 0.333" rpy="0.0 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="2.175" lower="-2.8973" upper="2.8973"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="2.175" lower="-1.7628" upper="1.7628"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.0 -0.316 1.934941942652818e-17" rpy="1.5707963267948966 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="2.175" lower="-2.8973" upper="2.8973"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0825 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="2.175" lower="-3.0718" upper="-0.0698"/>
  </joint>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="-0.0825 0.384 2.3513218543629182e-17" rpy="-1.5707963267948966 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="2.61" lower="-2.8973" upper="2.8973"/>
  </joint>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="2.61" lower="-0.0175" upper="3.7525"/>
  </joint>
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0.088 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="2.61" lower="-2.8973" upper="2.8973"/>
  </joint>
  <joint name="tool_fixed" type="fixed">
    <parent link="link7"/>
    <child link="tool"/>
    <origin xyz="0.0 0.0 0.107" rpy="0.0 -0.0 0.0"/>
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
