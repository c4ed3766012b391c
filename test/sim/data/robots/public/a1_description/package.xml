<?xml version="1.0"?>
<package format="2">
    <name>a1_description</name>
    <version>0.0.0</version>
    <description>The a1_description package</description>

    <maintainer email="laikago@unitree.cc">unitree</maintainer>
    <license>TODO</license>

    <buildtool_depend>catkin</buildtool_depend>
    <depend>roscpp</depend>
    <depend>std_msgs</depend>

</package>
