<?xml version="1.0"?>
<!-- KUKA LWR IV+ (LWR 4+) model Kinematics/limits: KUKA LWR4+ spec (DH 0.3105/0.4/0.39/0.078 m; cf. CentroEPiaggio/kuka-lwr lwr_description). Link 1-7 inertials: Gaz, Flacco, De Luca, ICRA 2016 parameter set re-expressed from DH to these link frames; inertia tensors projected to be physically consistent (masses and COMs unchanged). Base inertial: CAD estimate (kuka-isir/rtt_lwr). Every number and its source: lwr4plus.md beside this file. -->
<robot name="kuka_lwr4plus">
  <link name="world"/>
  <joint name="world_to_base" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="world"/>
    <child link="lwr_base_link"/>
  </joint>
  <link name="lwr_base_link">
    <inertial>
      <origin xyz="-0.000638499331 5.025385097e-06 0.04822899681" rpy="0 0 0"/>
      <mass value="1.210324544"/>
      <inertia ixx="0.002625605657" ixy="-5.275495005e-07" ixz="3.779402025e-05" iyy="0.002807246425" iyz="-2.569724701e-07" izz="0.003069982504"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.055" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.11"/></geometry>
    </collision>
  </link>
  <link name="lwr_link_1">
    <inertial>
      <origin xyz="-0.0216387515 0.0376881829 0.2105" rpy="0 0 0"/>
      <mass value="4.194815216"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.0018932828"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.2"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.2005" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>
  <link name="lwr_link_2">
    <inertial>
      <origin xyz="0.0003284751 -0.0041132249 0.0823647642" rpy="0 0 0"/>
      <mass value="4.299684774"/>
      <inertia ixx="0.04835172839" ixy="-3.174038542e-06" ixz="0.0001165883527" iyy="0.05000034539" iyz="-0.000896391558" izz="0.002542438905"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.2"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>
  <link name="lwr_link_3">
    <inertial>
      <origin xyz="0.0002593328 -0.000100257 0.0862568155" rpy="0 0 0"/>
      <mass value="3.658530333"/>
      <inertia ixx="0.04843093995" ixy="-1.5225687e-06" ixz="0.0002714126375" iyy="0.05000020575" iyz="0.0005598498072" izz="0.002314119202"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.2"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>
  <link name="lwr_link_4">
    <inertial>
      <origin xyz="-0.0014648843 -4.61e-05 0.148580959" rpy="0 0 0"/>
      <mass value="2.384667355"/>
      <inertia ixx="0.0124233226" ixy="2.25e-07" ixz="-0.0005187982" iyy="0.0072708907" iyz="-0.0005484476" izz="0.0099884782"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.2"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>
  <link name="lwr_link_5">
    <inertial>
      <origin xyz="-0.0003791484 0.0101255137 0.13