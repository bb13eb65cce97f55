"""The product's ROS environment defaults: loopback discovery, Fast DDS, the shipped profile."""
import xml.etree.ElementTree as ET

from sph_ros import ros_env

NS = {"f": "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"}


def test_defaults_fill_only_unset_variables():
    env = {"RMW_IMPLEMENTATION": "rmw_cyclonedds_cpp"}
    applied = ros_env.apply_defaults(env)
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    assert env["RMW_IMPLEMENTATION"] == "rmw_cyclonedds_cpp"  # the user's choice wins
    assert env["FASTRTPS_DEFAULT_PROFILES_FILE"] == str(ros_env.PROFILE)
    assert set(applied) == {"ROS_AUTOMATIC_DISCOVERY_RANGE", "FASTRTPS_DEFAULT_PROFILES_FILE"}
    env = {"ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"}
    ros_env.apply_defaults(env)
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SUBNET"


def test_profile_has_large_shared_memory_segments():
    root = ET.parse(ros_env.PROFILE).getroot()
    shm = [d for d in root.iterfind("f:transport_descriptors/f:transport_descriptor", NS)
           if d.findtext("f:type", namespaces=NS) == "SHM"]
    assert len(shm) == 1
    # a 100k-particle cloud is 33 bytes x 1e5 = 3.3 MB: it must fit one segment (ros-notes: 512 KB drops it)
    assert int(shm[0].findtext("f:segment_size", namespaces=NS)) >= 10 * 3.3e6
    participant = root.find("f:participant", NS)
    assert participant.get("is_default_profile") == "true"
    used = [t.text for t in participant.iterfind("f:rtps/f:userTransports/f:transport_id", NS)]
    assert shm[0].findtext("f:transport_id", namespaces=NS) in used
