<?xml version="1.0"?>
<!--
  A BlueROV2 Heavy written the way gz-sim users write it (tests of the
  restoring plugin, issue 12): ROS frames (base_link FLU), one collision box,
  gz-sim Hydrodynamics and Thruster blocks, thruster joints turned so each
  pushes along its joint's x axis, and no fathom blocks, so fathom's restoring
  plugin takes its defaults (neutrally buoyant, centre of buoyancy at the CoG)
  and follows the box at the surface. Coefficients as models/bluerov2_heavy.
-->
<robot name="bluerov2_gz">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="11.5"/>
      <inertia ixx="0.21" ixy="0" ixz="0" iyy="0.245" iyz="0" izz="0.245"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.457 0.338 0.25"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.457 0.338 0.25"/></geometry>
    </collision>
  </link>
  <link name="thruster1"/>
  <joint name="thruster1_joint" type="continuous">
    <parent link="base_link"/>
    <child link="base_link"/>
    <origin xyz="0.1355 -0.1 -0.0725" rpy="0 0 0.7853982"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="thruster2"/>
  <joint name="thruster2_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster2"/>
    <origin xyz="0.1355 0.1 -0.0725" rpy="0 0 -0.7853982"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="thruster3"/>
  <joint name="thruster3_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster3"/>
    <origin xyz="-0.1475 -0.1 -0.0725" rpy="0 0 2.3561945"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="thruster4"/>
  <joint name="thruster4_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster4"/>
    <origin xyz="-0.1475 0.1 -0.0725" rpy="0 0 -2.3561945"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="thruster5"/>
  <joint name="thruster5_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster5"/>
    <origin xyz="0.12 -0.22 -0.005" rpy="0 -1.5707963 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="thruster6"/>
  <joint name="thruster6_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster6"/>
    <origin xyz="0.12 0.22 -0.005" rpy="0 -1.5707963 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="thruster7"/>
  <joint name="thrusper7_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster7"/>
    <origin xyz="-0.12 -0.22 -0.005" rpy="0 -1.5707963 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="thruster8"/>
  <joint name="thruster8_joint" type="continuous">
    <parent link="base_link"/>
    <child link="thruster8"/>
    <origin xyz="-0.12 0.22 -0.005" rpy="0 -1.5707963 0"/>
    <axis xyz="1 0 0"/>
  </joint>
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
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>bluerov2_gz</namespace>
      <joint_name>thruster1_joint</joint_name>
      <thrust_coefficient>0.02</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.1</propeller_diameter>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>bluerov2_gz</namespace>
      <joint_name>thruster2_joint</joint_name>
      <thrust_coefficient>0.02</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.1</propeller_diameter>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>bluerov2_gz</namespace>
      <joint_name>thruster3_joint</joint_name>
      <thrust_coefficient>0.02</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.1</propeller_diameter>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>bluerov2_gz</namespace>
      <joint_name>thruster4_joint</joint_name>
      <thrust_coefficient>0.02</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.1</propeller_diameter>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>bluerov2_gz</namespace>
      <joint_name>thruster5_joint</joint_name>
      <thrust_coefficient>0.02</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.1</propeller_diameter>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>bluerov2_gz</namespace>
      <joint_name>thruster6_joint</joint_name>
      <thrust_coefficient>0.02</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.1</propeller_diameter>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>bluerov2_gz</namespace>
      <joint_name>thruster7_joint</joint_name>
      <thrust_coefficient>0.02</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.1ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ</propeller_diameter>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <namespace>bluerov2_gz</namespace>
      <joint_name>thruster8_joint</joint_name>
      <thrust_coefficient>0.02</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.1</propeller_diameter>
    </plugin>
  </gazebo>
</robot>
