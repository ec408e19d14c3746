<?xml version="1.0" encoding="utf-8"?>
<!-- The default front-left wheel, steer_tyre_urdf export config/front_left.yaml -->
<!-- Written by python -m steer_tyre_kinematics.parameters config -->
<robot name="wheel_body">
  <link name="wheel_body"/>
  <joint name="steering_joint" type="revolute">
    <parent link="wheel_body"/>
    <child link="knuckle"/>
    <origin xyz="0.03 -0.02 -0.3" rpy="0.0 0.0 0.0"/>
    <axis xyz="-0.0849382728375407 -0.2241381296391848 0.9708489010393035"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="10.0"/>
  </joint>
  <link name="knuckle">
    <inertial><origin xyz="-0.03 0.02 0.3" rpy="0.0 0.0 0.0"/><mass value="9.896016858807847"/><inertia ixx="0.039584067435231386" ixy="0.0" ixz="0.0" iyy="0.039584067435231386" iyz="0.0" izz="0.039584067435231386"/></inertial>
  </link>
  <joint name="wheel_joint" type="continuous">
    <parent link="knuckle"/>
    <child link="wheel"/>
    <origin xyz="-0.03 0.02 0.3" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
  </joint>
  <link name="wheel">
    <visual><origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><cylinder radius="0.3" length="0.2"/></geometry></visual>
    <collision><origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><cylinder radius="0.3" length="0.2"/></geometry></collision>
    <inertial><origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/><mass value="19.792033717615695"/><inertia ixx="0.5112942043717389" ixy="0.0" ixz="0.0" iyy="0.5112942043717389" iyz="0.0" izz="0.8906415172927062"/></inertial>
  </link>
</robot>
