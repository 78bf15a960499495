<?xml version="1.0"?>
<!--
  test_chain: a synthetic 6-DOF serial chain for the dynamics tests (tests/dynamics/test_against_kdl.cpp).
  It is shaped unlike the LWR on purpose, so that conventions the LWR happens not to exercise are checked:

  base_link -joint_1 (revolute, +z)-> link_1 -joint_2 (continuous, (0.6, 0, 0.8))-> link_2
    -bracket_joint (fixed, mid-chain)-> bracket -joint_3 (prismatic, (0, 0.6, -0.8))-> link_3
    -joint_4 (revolute, (0.36, 0.48, 0.8))-> link_4 -joint_5 (prismatic, (0.28, -0.96, 0))-> link_5
    -joint_6 (continuous, (-0.48, 0.64, 0.6))-> link_6 -tool_joint (fixed)-> tool
    -tool_tip_joint (fixed)-> tool_tip

  - Every joint origin except joint_1's has a non-zero rpy; the joint axes are exact unit vectors
    (rational components), mostly not along a frame axis.
  - Two fixed joints in the middle of the chain and at its tip: bracket (with its own inertial) is
    merged into link_2, tool (with its own inertial) and tool_tip (massless, a frame only) into link_6.
  - Every inertial has a non-zero origin rpy and a non-diagonal tensor. Each tensor is a uniform box
    (mass m, edges a, b, c: principal moments m (b² + c²) / 12, ...) rotated inside the inertial
    frame, rounded to 6 significant digits; all are positive definite and satisfy the triangle
    inequality with margin (every principal moment > 1e-4 kg m², and I_a + I_b ≥ 1.1 I_c for the
    largest moment I_c).
  - Every link has one collision primitive (sphere, cylinder or box); revolute and prismatic joints
    have position, velocity and effort limits, continuous joints velocity and effort limits only.
  Units: m, rad, kg, kg m².
-->
<robot name="test_chain">
  <link name="base_link">
    <inertial>
      <origin xyz="0.005 -0.003 0.05" rpy="0 0 0.4"/>
      <mass value="2.0"/>
      <inertia ixx="0.00593333" ixy="0" ixz="0" iyy="0.00593333" iyz="0" izz="0.00853333"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.1"/></geometry>
    </collision>
  </link>

  <joint name="joint_1" type="revolute">
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" velocity="2.0" effort="150"/>
  </joint>
  <link name="link_1">
    <inertial>
      <origin xyz="0.01 -0.02 0.12" rpy="0.1 0.2 -0.3"/>
      <mass value="2.5"/>
      <inertia ixx="0.021622" ixy="0.000120433" ixz="0.000863951" iyy="0.020447" iyz="0.0026911" izz="0.00559766"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.12" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.24"/></geometry>
    </collision>
  </link>

  <joint name="joint_2" type="continuous">
    <origin xyz="0.03 -0.02 0.25" rpy="0.4 -0.25 0.6"/>
    <parent link="link_1"/>
    <child link="link_2"/>
    <axis xyz="0.6 0 0.8"/>
    <limit velocity="2.5" effort="120"/>
  </joint>
  <link name="link_2">
    <inertial>
      <origin xyz="0.15 0.01 0.02" rpy="-0.2 0.1 0.35"/>
      <mass value="2.0"/>
      <inertia ixx="0.00351824" ixy="0.00253865" ixz="0.00350171" iyy="0.0199508" iyz="-0.00054325" izz="0.0198976"/>
    </inertial>
    <collision>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3 0.08 0.08"/></geometry>
    </collision>
  </link>

  <joint name="bracket_joint" type="fixed">
    <origin xyz="0.3 0 0.02" rpy="0 0.5 -0.2"/>
    <parent link="link_2"/>
    <child link="bracket"/>
  </joint>
  <link name="bracket">
    <inertial>
      <origin xyz="0.01 0 0.03" rpy="0.3 -0.4 0.1"/>
      <mass value="0.4"/>
      <inertia ixx="0.000207144" ixy="-1.87963e-05" ixz="2.05658e-06" iyy="0.000296059" iyz="-1.01454e-05" izz="0.000330131"/>
    </inertial>
    <collision>
      <origin xyz="0.01 0 0.03" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>

  <joint name="joint_3" type="prismatic">
    <origin xyz="0.02 0.01 0.06" rpy="-0.3 0.1 0.2"/>
    <parent link="bracket"/>
    <child link="link_3"/>
    <axis xyz="0 0.6 -0.8"/>
    <limit lower="-0.1" upper="0.15" velocity="0.5" effort="300"/>
  </joint>
  <link name="link_3">
    <inertial>
      <origin xyz="0 0.02 -0.05" rpy="0.5 0 -0.25"/>
      <mass value="1.2"/>
      <inertia ixx="0.00542983" ixy="-0.000168157" ixz="-0.000923701" iyy="0.00513459" iyz="-0.000856781" izz="0.00171558"/>
    </inertial>
    <collision>
      <origin xyz="0 0.02 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.07 0.09 0.22"/></geometry>
    </collision>
  </link>

  <joint name="joint_4" type="revolute">
    <origin xyz="0 0.05 -0.12" rpy="1.2 0 -0.4"/>
    <parent link="link_3"/>
    <child link="link_4"/>
    <axis xyz="0.36 0.48 0.8"/>
    <limit lower="-2.0" upper="1.7" velocity="3.0" effort="60"/>
  </joint>
  <link name="link_4">
    <inertial>
      <origin xyz="0.02 0.08 0.01" rpy="0 -0.6 0.2"/>
      <mass value="1.0"/>
      <inertia ixx="0.00371385" ixy="0.00031004" ixz="8.99381e-05" iyy="0.00138523" iyz="-0.00100228" izz="0.00345092"/>
    </inertial>
    <collision>
      <origin xyz="0.02 0.08 0.01" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.2"/></geometry>
    </collision>
  </link>

  <joint name="joint_5" type="prismatic">
    <origin xyz="0.1 0 0.05" rpy="0 -0.7 0.3"/>
    <parent link="link_4"/>
    <child link="link_5"/>
    <axis xyz="0.28 -0.96 0"/>
    <limit lower="-0.05" upper="0.2" velocity="0.4" effort="200"/>
  </joint>
  <link name="link_5">
    <inertial>
      <origin xyz="0.06 -0.01 0.0" rpy="0.7 0.2 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.000831183" ixy="-0.000476458" ixz="0.000362769" iyy="0.00144304" iyz="0.000198182" izz="0.00155244"/>
    </inertial>
    <collision>
      <origin xyz="0.06 0 0" rpy="0 0 0"/>
      <geometry><box size="0.16 0.06 0.06"/></geometry>
    </collision>
  </link>

  <joint name="joint_6" type="continuous">
    <origin xyz="0 -0.08 0.03" rpy="0.2 0.3 0.1"/>
    <parent link="link_5"/>
    <child link="link_6"/>
    <axis xyz="-0.48 0.64 0.6"/>
    <limit velocity="4.0" effort="20"/>
  </joint>
  <link name="link_6">
    <inertial>
      <origin xyz="0.01 0 0.06" rpy="-0.4 0 0.9"/>
      <mass value="0.5"/>
      <inertia ixx="0.00101397" ixy="-1.62926e-05" ixz="-8.61574e-06" iyy="0.000929773" iyz="0.000158664" izz="0.000397928"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.14"/></geometry>
    </collision>
  </link>

  <joint name="tool_joint" type="fixed">
    <origin xyz="0.02 0 0.09" rpy="0.5 -0.3 0.8"/>
    <parent link="link_6"/>
    <child link="tool"/>
  </joint>
  <link name="tool">
    <inertial>
      <origin xyz="0 0.005 0.07" rpy="0.15 0.25 -0.5"/>
      <mass value="0.3"/>
      <inertia ixx="0.000694661" ixy="1.21432e-05" ixz="1.90911e-06" iyy="0.000615713" iyz="-0.000192301" izz="0.000174625"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.16"/></geometry>
    </collision>
  </link>

  <joint name="tool_tip_joint" type="fixed">
    <origin xyz="0 0 0.16" rpy="0 0.2 0"/>
    <parent link="tool"/>
    <child link="tool_tip"/>
  </joint>
  <link name="tool_tip">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
</robot>
