"""Message building and logging (MCAP/rosbag2, Rerun); no ROS runtime needed."""
