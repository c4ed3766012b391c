<?xml version="1.0"?>
<!-- Test robot that makes ODE diverge: a 50 kg arm with a near-zero inertia on a 1e5 N m drive
     and a joint damping of 1e6 N m s/rad, applied as an explicit torque (unstable at any step). -->
<robot name="arm">
  <link name="body">
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="20.0"/>
      <inertia ixx="0.4333" ixy="0" ixz="0" iyy="0.4333" iyz="0" izz="0.8333"/>
    </inertial>
    <collision><origin xyz="0 0 0.05"/><geometry><box size="0.5 0.5 0.1"/></geometry></collision>
  </link>
  <link name="arm">
    <inertial>
      <origin xyz="0.15 0 0"/>
      <mass value="50.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="1e-9" iyz="0" izz="1e-9"/>
    </inertial>
    <collision><origin xyz="0.15 0 0" rpy="0 1.5707963 0"/><geometry><capsule radius="0.01" length="0.28"/></geometry></collision>
  </link>
  <link name="foot">
    <inertial><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="body"/><child link="arm"/>
    <origin xyz="0.25 0 0.3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="100000" velocity="10000"/>
    <dynamics damping="1000000"/>
  </joint>
  <joint name="foot_fixed" type="fixed">
    <parent link="arm"/><child link="foot"/>
    <origin xyz="0.3 0 0"/>
  </joint>
</robot>
