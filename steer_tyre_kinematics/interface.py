# Copyright 2026 The steer_tyre_kinematics authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""The node's ROS interface: topic names, message types and QoS depth, shared by the tools."""

NODE_NAME = 'steer_tyre_kinematics'

STEERING_ANGLE_TOPIC = 'steering_angle'
STEERING_ANGLE_TYPE = 'std_msgs/msg/Float64'
JOINT_STATES_TOPIC = 'joint_states'
JOINT_STATES_TYPE = 'sensor_msgs/msg/JointState'

WHEEL_POSE_TOPIC = 'wheel_pose'
CAMBER_TOPIC = 'camber'
CONTACT_DRIFT_TOPIC = 'contact_drift'
CONTACT_POINT_TOPIC = 'contact_point'

# Output topic -> message type, in the order the node publishes them.
OUTPUT_TOPICS = {
    WHEEL_POSE_TOPIC: 'geometry_msgs/msg/PoseStamped',
    CAMBER_TOPIC: 'std_msgs/msg/Float64',
    CONTACT_DRIFT_TOPIC: 'std_msgs/msg/Float64',
    CONTACT_POINT_TOPIC: 'geometry_msgs/msg/PointStamped',
}

# Outputs are RELIABLE and VOLATILE with a KEEP_LAST history of this depth. 100 messages hold
# 100 ms at 1 kHz: with 10, stalls of the shared machine lost inputs at 500 Hz (bench/run.py).
OUTPUT_QOS_DEPTH = 100
INPUT_QOS_DEPTH = 100
