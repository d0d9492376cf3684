<?xml version="1.0"?>
<!-- Smallest robot a sim::World accepts: torso and two feet, one revolute and one fixed joint. -->
<robot name="small_biped">
  <link name="torso">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.002"/></inertial>
    <collision name="torso"><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.1 0.1 0.18"/></geometry></collision>
  </link>
  <link name="lfoot">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.2"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0005"/></inertial>
    <collision name="lfoot"><origin xyz="0.02 0 0" rpy="0 0 0"/><geometry><box size="0.16 0.08 0.02"/></geometry></collision>
  </link>
  <link name="rfoot">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.2"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0005"/></inertial>
    <collision name="capsule"><origin xyz="0 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.02" length="0.1"/></geometry></collision>
    <visual><geometry><sphere radius="0.03"/></geometry></visual>
  </link>
  <joint name="lleg" type="revolute">
    <parent link="torso"/><child link="lfoot"/>
    <origin xyz="0 0.055 -0.3" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.5" velocity="6.0" effort="10.0"/>
  </joint>
  <joint name="rleg" type="fixed">
    <parent link="torso"/><child link="rfoot"/>
    <origin xyz="0 -0.055 -0.3" rpy="0 0 0"/>
  </joint>
</robot>
