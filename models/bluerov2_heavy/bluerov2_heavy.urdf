<?xml version="1.0"?>
<!--
  BlueROV2 Heavy (8 x T200), as used in the thesis (Table 3.3, section 3.6).
  Frames: ROS convention, base_link is body FLU (x forward, y left, z up) with its
  origin at the body origin CO = centre of gravity. The marine (FRD) numbers of
  VEHICLES.md are converted as (x, y, z)_FRD -> (x, -y, -z)_FLU.
  Thruster joints: <origin xyz> = thruster position, <axis xyz> = unit direction of
  the force a POSITIVE thrust puts on the vehicle, both in base_link FLU.
  Every number and its source: README.md next to this file.
-->
<robot name="bluerov2_heavy">

  <material name="frame_black"><color rgba="0.12 0.12 0.14 1"/></material>
  <material name="foam_blue"><color rgba="0.10 0.20 0.45 1"/></material>
  <material name="tube_clear"><color rgba="0.75 0.80 0.85 0.6"/></material>
  <material name="endcap_grey"><color rgba="0.45 0.47 0.50 1"/></material>
  <material name="thruster_grey"><color rgba="0.25 0.25 0.28 1"/></material>

  <link name="base_link">
    <!-- Rigid body: m, Ixx, Iyy, Izz from VEHICLES.md; CoG at CO. Diagonal inertia
         is the same in FLU and FRD. -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="11.5"/>
      <inertia ixx="0.21" ixy="0" ixz="0" iyy="0.245" iyz="0" izz="0.245"/>
    </inertial>

    <!-- Collision: the outer envelope of a real BlueROV2 Heavy, L x W x H. -->
    <collision name="hull">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.457 0.575 0.254"/></geometry>
    </collision>

    <!-- Visuals (cosmetic only): side frame plates, top buoyancy foam,
         electronics tube (4"), battery tube (3"). -->
    <visual name="frame_port">
      <origin xyz="0 0.2825 0" rpy="0 0 0"/>
      <geometry><box size="0.457 0.010 0.254"/></geometry>
      <material name="frame_black"/>
    </visual>
    <visual name="frame_starboard">
      <origin xyz="0 -0.2825 0" rpy="0 0 0"/>
      <geometry><box size="0.457 0.010 0.254"/></geometry>
      <material name="frame_black"/>
    </visual>
    <visual name="frame_bottom">
      <origin xyz="0 0 -0.122" rpy="0 0 0"/>
      <geometry><box size="0.400 0.555 0.010"/></geometry>
      <material name="frame_black"/>
    </visual>
    <visual name="foam_port">
      <origin xyz="0 0.150 0.092" rpy="0 0 0"/>
      <geometry><box size="0.440 0.140 0.070"/></geometry>
      <material name="foam_blue"/>
    </visual>
    <visual name="foam_starboard">
      <origin xyz="0 -0.150 0.092" rpy="0 0 0"/>
      <geometry><box size="0.440 0.140 0.070"/></geometry>
      <material name="foam_blue"/>
    </visual>
    <visual name="electronics_tube">
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.057" length="0.300"/></geometry>
      <material name="tube_clear"/>
    </visual>
    <visual name="electronics_front_cap">
      <origin xyz="0.155 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.057" length="0.010"/></geometry>
      <material name="endcap_grey"/>
    </visual>
    <visual name="battery_tube">
      <origin xyz="0 0 -0.090" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.035" length="0.160"/></geometry>
      <material name="endcap_grey"/>
    </visual>
  </link>

  <!-- Horizontal, vectored at 45 deg. FRD (VEHICLES.md):
       T1 (0.1355, 0.1, 0.0725) -> (0.707, -0.707, 0)
       T2 (0.1355, -0.1, 0.0725) -> (0.707, 0.707, 0)
       T3 (-0.1475, 0.1, 0.0725) -> (-0.707, -0.707, 0)
       T4 (-0.1475, -0.1, 0.0725) -> (-0.707, 0.707, 0)
       Thruster links carry no <inertial>: the vehicle mass stays exactly 11.5 kg.
       Visual cylinders are turned so their axis lies along the force direction. -->
  <link name="thruster1">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0.7853982"/>
      <geometry><cylinder radius="0.045" length="0.100"/></geometry>
      <material name="thruster_grey"/>
    </visual>
  </link>
  <joint name="thruster1_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster1"/>
    <origin xyz="0.1355 -0.1 -0.0725" rpy="0 0 0"/>
    <axis xyz="0.70710678 0.70710678 0"/>
  </joint>

  <link name="thruster2">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 -0.7853982"/>
      <geometry><cylinder radius="0.045" length="0.100"/></geometry>
      <material name="thruster_grey"/>
    </visual>
  </link>
  <joint name="thruster2_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster2"/>
    <origin xyz="0.1355 0.1 -0.0725" rpy="0 0 0"/>
    <axis xyz="0.70710678 -0.70710678 0"/>
  </joint>

  <link name="thruster3">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 2.3561945"/>
      <geometry><cylinder radius="0.045" length="0.100"/></geometry>
      <material name="thruster_grey"/>
    </visual>
  </link>
  <joint name="thruster3_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster3"/>
    <origin xyz="-0.1475 -0.1 -0.0725" rpy="0 0 0"/>
    <axis xyz="-0.70710678 0.70710678 0"/>
  </joint>

  <link name="thruster4">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 -2.3561945"/>
      <geometry><cylinder radius="0.045" length="0.100"/></geometry>
      <material name="thruster_grey"/>
    </visual>
  </link>
  <joint name="thruster4_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster4"/>
    <origin xyz="-0.1475 0.1 -0.0725" rpy="0 0 0"/>
    <axis xyz="-0.70710678 -0.70710678 0"/>
  </joint>

  <!-- Vertical, positive thrust pushes the vehicle up (-z FRD = +z FLU).
       Order as in the thesis stack's allocation matrix, FRD:
       T5 (0.12, 0.22, 0.005) front starboard, T6 (0.12, -0.22, 0.005) front port,
       T7 (-0.12, 0.22, 0.005) rear starboard, T8 (-0.12, -0.22, 0.005) rear port. -->
  <link name="thruster5">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.100"/></geometry>
      <material name="thruster_grey"/>
    </visual>
  </link>
  <joint name="thruster5_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster5"/>
    <origin xyz="0.12 -0.22 -0.005" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="thruster6">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.100"/></geometry>
      <material name="thruster_grey"/>
    </visual>
  </link>
  <joint name="thruster6_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster6"/>
    <origin xyz="0.12 0.22 -0.005" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="thruster7">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.100"/></geometry>
      <material name="thruster_grey"/>
    </visual>
  </link>
  <joint name="thruster7_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster7"/>
    <origin xyz="-0.12 -0.22 -0.005" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="thruster8">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.100"/></geometry>
      <material name="thruster_grey"/>
    </visual>
  </link>
  <joint name="thruster8_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster8"/>
    <origin xyz="-0.12 0.22 -0.005" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <!-- Added mass and damping (Fossen signs, all negative), base_link frame.
       gz-sim Hydrodynamics system element names. -->
  <gazebo>
    <plugin filename="gz-sim-hydrodynamics-system" name="gz::sim::systems::Hydrodynamics">
      <link_name>base_link</link_name>
      <water_density>1000</water_density>
      <xDotU>-27.08</xDotU>
      <yDotV>-25.95</yDotV>
      <zDotW>-29.9081</zDotW>
      <kDotP>-1.0</kDotP>
      <mDotQ>-1.0</mDotQ>
      <nDotR>-1.0</nDotR>
      <xU>-1.17</xU>
      <yV>-1.17</yV>
      <zW>-1.113</zW>
      <kP>-0.5</kP>
      <mQ>-0.5</mQ>
      <nR>-0.5</nR>
      <xUabsU>-46.27</xUabsU>
      <yVabsV>-46.27</yVabsV>
      <zWabsW>-50.278</zWabsW>
      <kPabsP>-1.0</kPabsP>
      <mQabsQ>-1.0</mQabsQ>
      <nRabsR>-1.0</nRabsR>
    </plugin>
  </gazebo>

  <!-- Gravity and buoyancy: neutrally buoyant (volume = m / rho = 11.5 / 1000),
       centre of buoyancy 0.02 m above the CoG. -->
  <gazebo>
    <plugin filename="fathom-restoring" name="fathom::Restoring">
      <volume>0.0115</volume>
      <center_of_buoyancy>0 0 0.02</center_of_buoyancy>
    </plugin>
  </gazebo>

  <!-- T200 thrust curve and first-order dynamics (thesis stack). -->
  <gazebo>
    <plugin filename="fathom-thrusters" name="fathom::Thrusters">
      <thruster joint="thruster1_joint"/>
      <thruster joint="thruster2_joint"/>
      <thruster joint="thruster3_joint"/>
      <thruster joint="thruster4_joint"/>
      <thruster joint="thruster5_joint"/>
      <thruster joint="thruster6_joint"/>
      <thruster joint="thruster7_joint"/>
      <thruster joint="thruster8_joint"/>
      <max_rpm>3200</max_rpm>
      <forward_coefficient>2.8126e-6</forward_coefficient>
      <reverse_coefficient>-2.4304e-6</reverse_coefficient>
      <time_constant>0.2</time_constant>
    </plugin>
  </gazebo>

  <!-- gz-sim Thruster systems, for loading the model in Gazebo. F = Ct rho D^4 w|w|
       with D = 0.076 m and Ct = 2.8126e-6 (60/2pi)^2 / (1000 0.076^4) = 7.6877e-3
       reproduces the forward curve; gz-sim has one coefficient for both directions. -->
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>bluerov2_heavy</namespace>
      <joint_name>thruster1_joint</joint_name>
      <thrust_coefficient>7.6877e-3</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.076</propeller_diameter>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>bluerov2_heavy</namespace>
      <joint_name>thruster2_joint</joint_name>
      <thrust_coefficient>7.6877e-3</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.076</propeller_diameter>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>bluerov2_heavy</namespace>
      <joint_name>thruster3_joint</joint_name>
      <thrust_coefficient>7.6877e-3</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.076</propeller_diameter>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>bluerov2_heavy</namespace>
      <joint_name>thruster4_joint</joint_name>
      <thrust_coefficient>7.6877e-3</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.076</propeller_diameter>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>bluerov2_heavy</namespace>
      <joint_name>thruster5_joint</joint_name>
      <thrust_coefficient>7.6877e-3</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.076</propeller_diameter>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>bluerov2_heavy</namespace>
      <joint_name>thruster6_joint</joint_name>
      <thrust_coefficient>7.6877e-3</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.076</propeller_diameter>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>bluerov2_heavy</namespace>
      <joint_name>thruster7_joint</joint_name>
      <thrust_coefficient>7.6877e-3</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.076</propeller_diameter>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>bluerov2_heavy</namespace>
      <joint_name>thruster8_joint</joint_name>
      <thrust_coefficient>7.6877e-3</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.076</propeller_diameter>
    </plugin>
  </gazebo>

</robot>
