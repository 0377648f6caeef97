<?xml version="1.0"?>
<!--
  MEDUSA, over-actuated version (thesis Table 3.2, section 3.5.1, eq. 3.19-3.20):
  two longitudinal hulls one above the other joined by a central frame, four
  horizontal thrusters at 45 deg and two vertical thrusters.
  Frames: ROS convention, base_link is body FLU (x forward, y left, z up) with its
  origin at the body origin CO = centre of gravity. Marine (FRD) numbers are
  converted as (x, y, z)_FRD -> (x, -y, -z)_FLU.
  Thruster joints: <origin xyz> = thruster position, <axis xyz> = unit direction of
  the force a POSITIVE thrust puts on the vehicle, both in base_link FLU.
  Every number, its source and which ones are assumptions: README.md next to this file.
-->
<robot name="medusa">

  <material name="hull_yellow"><color rgba="0.95 0.78 0.05 1"/></material>
  <material name="frame_alu"><color rgba="0.70 0.72 0.75 1"/></material>
  <material name="thruster_black"><color rgba="0.10 0.10 0.10 1"/></material>

  <link name="base_link">
    <!-- m, Izz: thesis Table 3.2 / section 3.5. Ixx, Iyy: assumptions (README). -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="30"/>
      <inertia ixx="1.35" ixy="0" ixz="0" iyy="5.05" iyz="0" izz="4.14"/>
    </inertial>

    <!-- Displacing geometry: upper and lower hull (cylinder, length 1.0 m,
         diameter 0.14 m, axes 0.40 m apart vertically) and the central frame
         between them (0.20 x 0.05 x 0.26 m box, touching both hulls).
         Full volume 2 pi 0.07^2 1.0 + 0.20 0.05 0.26 = 0.033388 m^3, centroid
         (0, 0, 0.05) FLU, i.e. 0.05 m above the CoG. -->
    <collision name="upper_hull">
      <origin xyz="0 0 0.25" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.07" length="1.0"/></geometry>
    </collision>
    <collision name="lower_hull">
      <origin xyz="0 0 -0.15" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.07" length="1.0"/></geometry>
    </collision>
    <collision name="central_frame">
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.20 0.05 0.26"/></geometry>
    </collision>

    <visual name="upper_hull">
      <origin xyz="0 0 0.25" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.07" length="1.0"/></geometry>
      <material name="hull_yellow"/>
    </visual>
    <visual name="lower_hull">
      <origin xyz="0 0 -0.15" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.07" length="1.0"/></geometry>
      <material name="hull_yellow"/>
    </visual>
    <visual name="central_frame">
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.20 0.05 0.26"/></geometry>
      <material name="frame_alu"/>
    </visual>
    <!-- Cosmetic only (not counted in the volume): thruster arms and a GNSS/radio mast. -->
    <visual name="horizontal_thruster_arm">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.40 0.02"/></geometry>
      <material name="frame_alu"/>
    </visual>
    <visual name="vertical_thruster_arm">
      <origin xyz="-0.087 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.24 0.02"/></geometry>
      <material name="frame_alu"/>
    </visual>
    <visual name="mast">
      <origin xyz="-0.30 0 0.45" rpy="0 0 0"/>
      <geometry><cylinder radius="0.012" length="0.33"/></geometry>
      <material name="frame_alu"/>
    </visual>
  </link>

  <!-- Horizontal, 45 deg, eq. 3.19 with the arms of eq. 3.20 (FRD):
       T1 (0, -0.20, 0) -> (0.707, -0.707, 0)    T2 (0, 0.20, 0) -> (0.707, 0.707, 0)
       T3 (0,  0.20, 0) -> (0.707, -0.707, 0)    T4 (0, -0.20, 0) -> (0.707, 0.707, 0)
       T1/T4 and T2/T3 share a position, as l_x = 0 in eq. 3.20.
       Thruster links carry no <inertial>: the vehicle mass stays exactly 30 kg. -->
  <link name="thruster1">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0.7853982"/>
      <geometry><cylinder radius="0.035" length="0.12"/></geometry>
      <material name="thruster_black"/>
    </visual>
  </link>
  <joint name="thruster1_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster1"/>
    <origin xyz="0 0.20 0" rpy="0 0 0"/>
    <axis xyz="0.70710678 0.70710678 0"/>
  </joint>

  <link name="thruster2">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 -0.7853982"/>
      <geometry><cylinder radius="0.035" length="0.12"/></geometry>
      <material name="thruster_black"/>
    </visual>
  </link>
  <joint name="thruster2_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster2"/>
    <origin xyz="0 -0.20 0" rpy="0 0 0"/>
    <axis xyz="0.70710678 -0.70710678 0"/>
  </joint>

  <link name="thruster3">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0.7853982"/>
      <geometry><cylinder radius="0.035" length="0.12"/></geometry>
      <material name="thruster_black"/>
    </visual>
  </link>
  <joint name="thruster3_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster3"/>
    <origin xyz="0 -0.20 0" rpy="0 0 0"/>
    <axis xyz="0.70710678 0.70710678 0"/>
  </joint>

  <link name="thruster4">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 -0.7853982"/>
      <geometry><cylinder radius="0.035" length="0.12"/></geometry>
      <material name="thruster_black"/>
    </visual>
  </link>
  <joint name="thruster4_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster4"/>
    <origin xyz="0 0.20 0" rpy="0 0 0"/>
    <axis xyz="0.70710678 -0.70710678 0"/>
  </joint>

  <!-- Vertical, positive thrust pushes the vehicle up (-z FRD = +z FLU), FRD:
       T5 (-0.087, -0.12, 0) port, T6 (-0.087, 0.12, 0) starboard (assumption). -->
  <link name="thruster5">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.12"/></geometry>
      <material name="thruster_black"/>
    </visual>
  </link>
  <joint name="thruster5_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster5"/>
    <origin xyz="-0.087 0.12 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="thruster6">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.12"/></geometry>
      <material name="thruster_black"/>
    </visual>
  </link>
  <joint name="thruster6_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster6"/>
    <origin xyz="-0.087 -0.12 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <!-- Added mass and damping (Fossen signs, all negative), base_link frame.
       Surge, sway, yaw: thesis Table 3.2. Heave, roll, pitch: assumptions (README). -->
  <gazebo>
    <plugin filename="gz-sim-hydrodynamics-system" name="gz::sim::systems::Hydrodynamics">
      <link_name>base_link</link_name>
      <water_density>1000</water_density>
      <xDotU>-25.0</xDotU>
      <yDotV>-2.325</yDotV>
      <zDotW>-30.8</zDotW>
      <kDotP>-1.3</kDotP>
      <mDotQ>-2.57</mDotQ>
      <nDotR>-8.69</nDotR>
      <xU>-0.2</xU>
      <yV>-55.117</yV>
      <zW>-4.1879</zW>
      <kP>-2.3</kP>
      <mQ>-0.35</mQ>
      <nR>-4.14</nR>
      <xUabsU>-19.5</xUabsU>
      <yVabsV>-147.9</yVabsV>
      <zWabsW>-40.9649</zWabsW>
      <kPabsP>-1.4</kPabsP>
      <mQabsQ>-1.28</mQabsQ>
      <nRabsR>-6.23</nRabsR>
    </plugin>
  </gazebo>

  <!-- Gravity and buoyancy: volume of the hull geometry above (positively buoyant
       when fully submerged: 33.39 kg of water for a 30 kg vehicle), centre of
       buoyancy at the hull centroid. -->
  <gazebo>
    <plugin filename="fathom-restoring" name="fathom::Restoring">
      <volume>0.033388</volume>
      <center_of_buoyancy>0 0 0.05</center_of_buoyancy>
    </plugin>
  </gazebo>

  <!-- Thrust curve F = +-1.77778e-6 RPM^2 (36 N at 4500 RPM), first order 0.1 s. -->
  <gazebo>
    <plugin filename="fathom-thrusters" name="fathom::Thrusters">
      <thruster joint="thruster1_joint"/>
      <thruster joint="thruster2_joint"/>
      <thruster joint="thruster3_joint"/>
      <thruster joint="thruster4_joint"/>
      <thruster joint="thruster5_joint"/>
      <thruster joint="thruster6_joint"/>
      <max_rpm>4500</max_rpm>
      <forward_coefficient>1.77778e-6</forward_coefficient>
      <reverse_coefficient>-1.77778e-6</reverse_coefficient>
      <time_constant>0.1</time_constant>
    </plugin>
  </gazebo>

  <!-- gz-sim Thruster systems, for loading the model in Gazebo. F = Ct rho D^4 w|w|
       with D = 0.075 m (assumption) and Ct = 1.77778e-6 (60/2pi)^2 / (1000 0.075^4)
       = 5.1236e-3 reproduces the thrust curve (symmetric, as gz-sim's is). -->
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>medusa</namespace>
      <joint_name>thruster1_joint</joint_name>
      <thrust_coefficient>5.1236e-3</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.075</propeller_diameter>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>medusa</namespace>
      <joint_name>thruster2_joint</joint_name>
      <thrust_coefficient>5.1236e-3</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.075</propeller_diameter>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>medusa</namespace>
      <joint_name>thruster3_joint</joint_name>
      <thrust_coefficient>5.1236e-3</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.075</propeller_diameter>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>medusa</namespace>
      <joint_name>thruster4_joint</joint_name>
      <thrust_coefficient>5.1236e-3</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.075</propeller_diameter>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>medusa</namespace>
      <joint_name>thruster5_joint</joint_name>
      <thrust_coefficient>5.1236e-3</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.075</propeller_diameter>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>medusa</namespace>
      <joint_name>thruster6_joint</joint_name>
      <thrust_coefficient>5.1236e-3</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.075</propeller_diameter>
    </plugin>
  </gazebo>

</robot>
