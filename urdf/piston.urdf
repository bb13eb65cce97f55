<?xml version="1.0"?>
<!-- The piston wavemaker of config/wave_flume_deck_2d.yaml as a prismatic joint, for
     robot_state_publisher (launch/solver.launch.py, robot_state_publisher:=true). The joint is named
     after the wavemaker, as in sph/wavemaker/joint_states; its origin is the paddle's rest position
     x = 0.3 m in sph_world, its limits the scene's (stroke 0.2 m, velocity 1.0 m/s); the paddle spans
     the tank's height (0.8 m), drawn 0.2 m wide (the scene is 2D, in the y = 0 plane). -->
<robot name="sph_ros_piston">
  <link name="sph_world"/>
  <link name="piston_paddle">
    <visual>
      <origin xyz="0 0 0.4"/>
      <geometry><box size="0.025 0.2 0.8"/></geometry>
      <material name="steel"><color rgba="0.4 0.45 0.5 0.9"/></material>
    </visual>
  </link>
  <joint name="piston" type="prismatic">
    <parent link="sph_world"/>
    <child link="piston_paddle"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2" upper="0.2" velocity="1.0" effort="1000000"/>
  </joint>
</robot>
