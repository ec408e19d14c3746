<?xml version="1.0" encoding="utf-8"?>
<!-- The default car's steered front axle, steer_tyre_urdf export config/axle.yaml -->
<!-- Written by python -m steer_tyre_kinematics.parameters config -->
<robot name="front_axle">
  <link name="front_axle"/>
  <joint name="left_steering_joint" type="revolute">
    <parent link="front_axle"/>
    <child link="left_knuckle"/>
    <origin xyz="0.03 0.78 -0.3" rpy="0.0 0.0 0.0"/>
    <axis xyz="-0.0849382728375407 -0.2241381296391848 0.9708489010393035"/>
    <limit lower="-0.5811163545268813" upper="0.9745451893733468" effort="10000.0" velocity="10.0"/>
  </joint>
  <link name="left_knuckle">
    <inertial><origin xyz="-0.03 0.02 0.3" rpy="0.0 0.0 0.0"/><mass value="9.896016858807847"/><inertia ixx="0.039584067435231386" ixy="0.0" ixz="0.0" iyy="0.039584067435231386" iyz="0.0" izz="0.039584067435231386"/></inertial>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="left_knuckle"/>
    <child link="left_wheel"/>
    <origin xyz="-0.03 0.02 0.3" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
  </joint>
  <link name="left_wheel">
    <visual><origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><cylinder radius="0.3" length="0.2"/></geometry></visual>
    <collision><origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><cylinder radius="0.3" length="0.2"/></geometry></collision>
    <inertial><origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/><mass value="19.792033717615695"/><inertia ixx="0.5112942043717389" ixy="0.0" ixz="0.0" iyy="0.5112942043717389" iyz="0.0" izz="0.8906415172927062"/></inertial>
  </link>
  <joint name="right_steering_joint" type="revolute">
    <parent link="front_axle"/>
    <child link="right_knuckle"/>
    <origin xyz="0.03 -0.78 -0.3" rpy="0.0 0.0 0.0"/>
    <axis xyz="-0.0849382728375407 0.2241381296391848 0.9708489010393035"/>
    <limit lower="-0.9745451893733468" upper="0.5811163545268813" effort="10000.0" velocity="10.0"/>
  </joint>
  <link name="right_knuckle">
    <inertial><origin xyz="-0.03 -0.02 0.3" rpy="0.0 0.0 0.0"/><mass value="9.896016858807847"/><inertia ixx="0.039584067435231386" ixy="0.0" ixz="0.0" iyy="0.039584067435231386" iyz="0.0" izz="0.039584067435231386"/></inertial>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="right_knuckle"/>
    <child link="right_wheel"/>
    <origin xyz="-0.03 -0.02 0.3" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
  </joint>
  <link name="right_wheel">
    <visual><origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><cylinder radius="0.3" length="0.2"/></geometry></visual>
    <collision><origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><cylinder radius="0.3" length="0.2"/></geometry></collision>
    <inertial><origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/><mass value="19.792033717615695"/><inertia ixx="0.5112942043717389" ixy="0.0" ixz="0.0" iyy="0.5112942043717389" iyz="0.0" izz="0.8906415172927062"/></inertial>
  </link>
  <joint name="rack_joint" type="fixed">
    <parent link="front_axle"/>
    <child link="rack"/>
    <origin xyz="-0.14 0.0 -0.05" rpy="1.5707963267948966 0.0 0.0"/>
  </joint>
  <link name="rack">
    <visual><geometry><cylinder radius="0.02" length="0.76"/></geometry></visual>
  </link>
  <joint name="left_tie_rod_joint" type="fixed">
    <parent link="front_axle"/>
    <child link="left_tie_rod"/>
    <origin xyz="-0.14 0.53 -0.05" rpy="1.5707963267948966 -0.0 3.141592653589793"/>
  </joint>
  <link name="left_tie_rod">
    <visual><geometry><cylinder radius="0.01" length="0.30000000000000004"/></geometry></visual>
  </link>
  <joint name="right_tie_rod_joint" type="fixed">
    <parent link="front_axle"/>
    <child link="right_tie_rod"/>
    <origin xyz="-0.14 -0.53 -0.05" rpy="1.5707963267948966 0.0 0.0"/>
  </joint>
  <link name="right_tie_rod">
    <visual><geometry><cylinder radius="0.01" length="0.30000000000000004"/></geometry></visual>
  </link>
</robot>
