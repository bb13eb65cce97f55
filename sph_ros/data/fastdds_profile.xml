<?xml version="1.0" encoding="UTF-8"?>
<!-- sph_ros default Fast DDS profile (FASTRTPS_DEFAULT_PROFILES_FILE, set by sph_ros.ros_env when unset).
     Local traffic goes through shared memory with 32 MB segments, so a particle cloud of up to ~1M
     points (33 bytes each) fits in one segment; the default 512 KB segments drop large clouds under
     best-effort QoS. UDPv4 stays for discovery and for peers on other hosts (when the discovery
     range allows them). -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>sph_ros_shm</transport_id>
      <type>SHM</type>
      <segment_size>33554432</segment_size>
      <maxMessageSize>33554432</maxMessageSize>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>sph_ros_udp</transport_id>
      <type>UDPv4</type>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="sph_ros_participant" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>sph_ros_shm</transport_id>
        <transport_id>sph_ros_udp</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
