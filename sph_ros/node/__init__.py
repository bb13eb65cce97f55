"""The ROS 2 side of sph_ros: the solver node, the example controller, log replay.

Import sph_ros.ros_env (and call apply_defaults) before rclpy; the entry points here do it."""
