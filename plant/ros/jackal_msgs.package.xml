<?xml version="1.0"?>
<!-- Copied by CMake into <build>/ros/jackal_msgs with msg/Drive.msg, so that the ROS
     tools (rosmsg show/md5, rostopic echo) know the Jackal's Drive message without
     Clearpath's packages. Only Drive is defined: it is all that aidrive uses. -->
<package format="2">
  <name>jackal_msgs</name>
  <version>0.0.0</version>
  <description>The Drive message of the Clearpath Jackal (text from its jackal_msgs)</description>
  <maintainer email="aidrive@example.com">aidrive</maintainer>
  <license>BSD</license>
  <depend>std_msgs</depend>
</package>
