<?xml version="1.0"?>
<!--
  A test vehicle whose added mass dominates and couples the degrees of freedom
  (issue 12 part 2, tests/sim/test_integrator.cc): the case where first-order
  stepping is worst. Not a real vehicle.
  Frames: base_link is body FLU (ROS), origin = the body origin CO; the CoG is
  offset from it by a few cm in all three axes. Hydrodynamic coefficients are
  gz-sim's names and Fossen signs in base_link FLU (fathom converts to FRD:
  M_FRD = S M_FLU S, S = diag(1, -1, -1, 1, -1, -1)).
  Added mass against the rigid body (m = 10 kg, Iyy = 0.5 kg m^2):
    sway 70 kg (7 m), heave 65 kg (6.5 m), surge 6 kg, pitch 3.0 kg m^2 (6 Iyy),
    couplings heave-pitch zDotQ = mDotW, sway-yaw yDotR = nDotV, surge-heave
    xDotW = zDotU: M_A symmetric and positive definite (its 3x3 blocks are
    diagonally dominant).
-->
<robot name="coupled_added_mass">
  <link name="base_link">
    <inertial>
      <origin xyz="0.04 0.015 -0.03" rpy="0 0 0"/>
      <mass value="10.0"/>
      <inertia ixx="0.15" ixy="0.01" ixz="-0.02" iyy="0.5" iyz="0.005" izz="0.55"/>
    </inertial>
    <collision name="hull">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.6 0.3 0.25"/></geometry>
    </collision>
    <visual name="hull">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.6 0.3 0.25"/></geometry>
    </visual>
  </link>
  <gazebo>
    <plugin filename="gz-sim-hydrodynamics-system" name="gz::sim::systems::Hydrodynamics">
      <link_name>base_link</link_name>
      <water_density>1000</water_density>
      <xDotU>-6.0</xDotU>
      <yDotV>-70.0</yDotV>
      <zDotW>-65.0</zDotW>
      <kDotP>-0.4</kDotP>
      <mDotQ>-3.0</mDotQ>
      <nDotR>-1.5</nDotR>
      <zDotQ>-2.5</zDotQ>
      <mDotW>-2.5</mDotW>
      <yDotR>-3.0</yDotR>
      <nDotV>-3.0</nDotV>
      <xDotW>-1.0</xDotW>
      <zDotU>-1.0</zDotU>
      <xU>-4.0</xU>
      <yV>-15.0</yV>
      <zW>-15.0</zW>
      <kP>-0.8</kP>
      <mQ>-1.5</mQ>
      <nR>-0.8</nR>
      <mW>-1.0</mW>
      <xUabsU>-8.0</xUabsU>
      <yVabsV>-40.0</yVabsV>
      <zWabsW>-40.0</zWabsW>
      <kPabsP>-0.5</kPabsP>
      <mQabsQ>-1.0</mQabsQ>
      <nRabsR>-0.5</nRabsR>
      <yVabsR>-2.0</yVabsR>
    </plugin>
  </gazebo>
  <!-- Slightly buoyant (B - W = 0.98 N), centre of buoyancy 5 cm above the origin. -->
  <gazebo>
    <plugin filename="fathom-restoring" name="fathom::Restoring">
      <volume>0.0101</volume>
      <center_of_buoyancy>0.01 0 0.05</center_of_buoyancy>
    </plugin>
  </gazebo>
</robot>
