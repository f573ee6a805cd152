<?xml version='1.0' encoding='utf-8'?>
<robot name="ur5_dh">
  <link name="base_link"/>
  <link name="link0">
    <visual name="pedestal">
      <geometry>
        <cylinder radius="0.0834" length="0.0834"/>
      </geometry>
      <origin xyz="0.0 0.0 -0.0417" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_base"/>
    </visual>
    <collision name="pedestal">
      <geometry>
        <cylinder radius="0.0834" length="0.0834"/>
      </geometry>
      <origin xyz="0.0 0.0 -0.0417" rpy="0.0 -0.0 0.0"/>
    </collision>
  </link>
  <link name="rotor1">
    <visual name="rotor1_hub">
      <geometry>
        <cylinder radius="0.05004" length="0.10842"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
    <visual name="rotor1_bone0">
      <geometry>
        <cylinder radius="0.03336" length="0.089159"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0445795" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_link"/>
    </visual>
    <collision name="rotor1_bone0">
      <geometry>
        <cylinder radius="0.03336" length="0.089159"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0445795" rpy="0.0 -0.0 0.0"/>
    </collision>
  </link>
  <link name="link1"/>
  <link name="rotor2">
    <visual name="rotor2_hub">
      <geometry>
        <cylinder radius="0.05004" length="0.10842"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
    <visual name="rotor2_bone1">
      <geometry>
        <cylinder radius="0.03336" length="0.425"/>
      </geometry>
      <origin xyz="-0.2125 0.0 0.0" rpy="-0.0 -1.5707963267948966 0.0"/>
      <material name="armkit_link"/>
    </visual>
    <collision name="rotor2_bone1">
      <geometry>
        <cylinder radius="0.03336" length="0.425"/>
      </geometry>
      <origin xyz="-0.2125 0.0 0.0" rpy="-0.0 -1.5707963267948966 0.0"/>
    </collision>
  </link>
  <link name="link2"/>
  <link name="rotor3">
    <visual name="rotor3_hub">
      <geometry>
        <cylinder radius="0.05004" length="0.10842"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
    <visual name="rotor3_bone1">
      <geometry>
        <cylinder radius="0.03336" length="0.39225"/>
      </geometry>
      <origin xyz="-0.196125 0.0 0.0" rpy="-0.0 -1.5707963267948966 0.0"/>
      <material name="armkit_link"/>
    </visual>
    <collision name="rotor3_bone1">
      <geometry>
        <cylinder radius="0.03336" length="0.39225"/>
      </geometry>
      <origin xyz="-0.196125 0.0 0.0" rpy="-0.0 -1.5707963267948966 0.0"/>
    </collision>
  </link>
  <link name="link3"/>
  <link name="rotor4">
    <visual name="rotor4_hub">
      <geometry>
        <cylinder radius="0.05004" length="0.10842"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
    <visual name="rotor4_bone0">
      <geometry>
        <cylinder radius="0.03336" length="0.10915"/>
      </geometry>
      <origin xyz="0.0 0.0 0.054575" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_link"/>
    </visual>
    <collision name="rotor4_bone0">
      <geometry>
        <cylinder radius="0.03336" length="0.10915"/>
      </geometry>
      <origin xyz="0.0 0.0 0.054575" rpy="0.0 -0.0 0.0"/>
    </collision>
  </link>
  <link name="link4"/>
  <link name="rotor5">
    <visual name="rotor5_hub">
      <geometry>
        <cylinder radius="0.05004" length="0.10842"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
    <visual name="rotor5_bone0">
      <geometry>
        <cylinder radius="0.03336" length="0.09465"/>
      </geometry>
      <origin xyz="0.0 0.0 0.047325" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_link"/>
    </visual>
    <collision name="rotor5_bone0">
      <geometry>
        <cylinder radius="0.03336" length="0.09465"/>
      </geometry>
      <origin xyz="0.0 0.0 0.047325" rpy="0.0 -0.0 0.0"/>
    </collision>
  </link>
  <link name="link5"/>
  <link name="rotor6">
    <visual name="rotor6_hub">
      <geometry>
        <cylinder radius="0.05004" length="0.10842"/>
      </geometry>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_joint"/>
    </visual>
    <visual name="rotor6_bone0">
      <geometry>
        <cylinder radius="0.03336" length="0.0823"/>
      </geometry>
      <origin xyz="0.0 0.0 0.04115" rpy="0.0 -0.0 0.0"/>
      <material name="armkit_link"/>
    </visual>
    <collision name="rotor6_bone0">
      <geometry>
        <cylinder radius="0.03336" length="0.0823"/>
      </geometry>
      <origin xyz="0.0 0.0 0.04115" rpy="0.0 -0.0 0.0"/>
    </collision>
  </link>
  <link name="link6"/>
  <link name="tool">
    <visual name="tool_tip">
      <geometry>
        <box size="0.05004 0.05004 0.02502"/>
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
    <limit effort="0.0" velocity="3.141592653589793" lower="-6.283185307179586" upper="6.283185307179586"/>
  </joint>
  <joint name="link1_fixed" type="fixed">
    <parent link="rotor1"/>
    <child link="link1"/>
    <origin xyz="0.0 0.0 0.089159" rpy="1.5707963267948966 -0.0 0.0"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="rotor2"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="3.141592653589793" lower="-6.283185307179586" upper="6.283185307179586"/>
  </joint>
  <joint name="link2_fixed" type="fixed">
    <parent link="rotor2"/>
    <child link="link2"/>
    <origin xyz="-0.425 0.0 0.0" rpy="0.0 -0.0 0.0"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="rotor3"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="3.141592653589793" lower="-6.283185307179586" upper="6.283185307179586"/>
  </joint>
  <joint name="link3_fixed" type="fixed">
    <parent link="rotor3"/>
    <child link="link3"/>
    <origin xyz="-0.39225 0.0 0.0" rpy="0.0 -0.0 0.0"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="rotor4"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="3.141592653589793" lower="-6.283185307179586" upper="6.283185307179586"/>
  </joint>
  <joint name="link4_fixed" type="fixed">
    <parent link="rotor4"/>
    <child link="link4"/>
    <origin xyz="0.0 0.0 0.10915" rpy="1.5707963267948966 -0.0 0.0"/>
  </joint>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="rotor5"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="3.141592653589793" lower="-6.283185307179586" upper="6.283185307179586"/>
  </joint>
  <joint name="link5_fixed" type="fixed">
    <parent link="rotor5"/>
    <child link="link5"/>
    <origin xyz="0.0 0.0 0.09465" rpy="-1.5707963267948966 -0.0 0.0"/>
  </joint>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="rotor6"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit effort="0.0" velocity="3.141592653589793" lower="-6.283185307179586" upper="6.283185307179586"/>
  </joint>
  <joint name="link6_fixed" type="fixed">
    <parent link="rotor6"/>
    <child link="link6"/>
    <origin xyz="0.0 0.0 0.0823" rpy="0.0 -0.0 0.0"/>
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
