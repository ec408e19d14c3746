<?xml version="1.0" encoding="utf-8"?>
<!-- The default car's steered front axle as a xacro macro, steer_tyre_urdf export config/axle.yaml (xacro) -->
<!-- Written by python -m steer_tyre_kinematics.parameters config -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="steer_tyre_axle" params="parent prefix:=''">
    <joint name="${prefix}left_steering_joint" type="revolute">
      <parent link="${parent}"/>
      <child link="${prefix}left_knuckle"/>
      <origin xyz="0.03 0.78 -0.3" rpy="0.0 0.0 0.0"/>
      <axis xyz="-0.0849382728375407 -0.2241381296391848 0.9708489010393035"/>
      <limit lower="-0.5811163545268813" upper="0.9745451893733468" effort="10000.0" velocity="10.0"/>
    </joint>
    <link name="${prefix}left_knuckle">
      <inertial><origin xyz="-0.03 0.02 0.3" rpy="0.0 0.0 0.0"/><mass value="9.896016858807847"/><inertia ixx="0.039584067435231386" ixy="0.0" ixz="0.0" iyy="0.039584067435231386" iyz="0.0" izz="0.039584067435231386"/></inertial>
    </link>
    <joint name="${prefix}left_wheel_joint" type="continuous">
      <parent link="${prefix}left_knuckle"/>
      <child link="${prefix}left_wheel"/>
      <origin xyz="-0.03 0.02 0.3" rpy="0.0 0.0 0.0"/>
      <axis xyz="0.0 1.0 0.0"/>
    </joint>
    <link name="${prefix}left_wheel">
      <visual><origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><cylinder radius="0.3" length="0.2"/></geometry></visual>
      <collision><origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><cylinder radius="0.3" length="0.2"/></geometry></collision>
      <inertial><origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/><mass value="19.792033717615695"/><inertia ixx="0.5112942043717389" ixy="0.0" ixz="0.0" iyy="0.5112942043717389" iyz="0.0" izz="0.8906415172927062"/></inertial>
    </link>
    <joint name="${prefix}right_steering_joint" type="revolute">
      <parent link="${parent}"/>
      <child link="${prefix}right_knuckle"/>
      <origin xyz="0.03 -0.78 -0.3" rpy="0.0 0.0 0.0"/>
      <axis xyz="-0.0849382728375407 0.2241381296391848 0.9708489010393035"/>
      <limit lower="-0.9745451893733468" upper="0.5811163545268813" effort="10000.0" velocity="10.0"/>
    </joint>
    <link name="${prefix}right_knuckle">
      <inertial><origin xyz="-0.03 -0.02 0.3" rpy="0.0 0.0 0.0"/><mass value="9.896016858807847"/><inertia ixx="0.039584067435231386" ixy="0.0" ixz="0.0" iyy="0.039584067435231386" iyz="0.0" izz="0.039584067435231386"/></inertial>
    </link>
    <joint name="${prefix}right_wheel_joint" type="continuous">
      <parent link="${prefix}right_knuckle"/>
      <child link="${prefix}right_wheel"/>
      <origin xyz="-0.03 -0.02 0.3" rpy="0.0 0.0 0.0"/>
      <axis xyz="0.0 1.0 0.0"/>
    </joint>
    <link name="${prefix}right_wheel">
      <visual><origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><cylinder radius="0.3" length="0.2"/></geometry></visual>
      <collision><origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><cylinder radius="0.3" length="0.2"/></geometry></collision>
      <inertial><origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/><mass value="19.792033717615695"/><inertia ixx="0.5112942043717389" ixy="0.0" ixz="0.0" iyy="0.5112942043717389" iyz="0.0" izz="0.8906415172927062"/></inertial>
    </link>
    <joint name="${prefix}rack_joint" type="fixed">
      <parent link="${parent}"/>
      <child link="${prefix}rack"/>
      <origin xyz="-0.14 0.0 -0.05" rpy="1.5707963267948966 0.0 0.0"/>
    </joint>
    <link name="${prefix}rack">
      <visual><geometry><cylinder radius="0.02" length="0.76"/></geometry></visual>
    </link>
    <joint name="${prefix}left_tie_rod_joint" type="fixed">
      <parent link="${parent}"/>
      <child link="${prefix}left_tie_rod"/>
      <origin xyz="-0.14 0.53 -0.05" rpy="1.5707963267948966 -0.0 3.141592653589793"/>
    </joint>
    <link name="${prefix}left_tie_rod">
      <visual><geometry><cylinder radius="0.01" length="0.30000000000000004"/></geometry></visual>
    </link>
    <joint name="${prefix}right_tie_rod_joint" type="fixed">
      <parent link="${parent}"/>
      <child link="${prefix}right_tie_rod"/>
      <origin xyz="-0.14 -0.53 -0.05" rpy="1.5707963267948966 0.0 0.0"/>
    </joint>
    <link name="${prefix}right_tie_rod">
      <visual><geometry><cylinder radius="0.01" length="0.30000000000000004"/></geometry></visual>
    </link>
  </xacro:macro>
</robot>
