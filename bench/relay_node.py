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

"""
The floor of steer_tyre_node: its subscription and its publishers, no kinematics.

For every sensor_msgs/msg/JointState on joint_states (the node's input QoS) the relay publishes
the node's four output types, in the node's order, on its output topics with its output QoS:
fixed content, except the header stamps, copied from the input as the node copies them, so that
the same harness can time it. It spins on the executor named by its read-only parameter
``executor`` through the node's own spin(); it does not look up a joint or solve anything.

Usage: python bench/relay_node.py --ros-args -r __ns:=/relay -p executor:=events
"""

import sys

from geometry_msgs.msg import PointStamped
from geometry_msgs.msg import PoseStamped
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64
from steer_tyre_kinematics.interface import JOINT_STATES_TOPIC
from steer_tyre_kinematics.node import create_output_publishers
from steer_tyre_kinematics.node import input_qos
from steer_tyre_kinematics.node import main
from steer_tyre_kinematics.node import parameter_descriptor
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import ParameterError
from steer_tyre_kinematics.parameters import SPECS


class RelayNode(Node):
    """Republishes fixed wheel outputs, stamped as its JointState input, for each input."""

    def __init__(self):
        super().__init__('steer_tyre_relay')
        spec = SPECS['executor']
        reason = spec.reason_to_reject(
            self.declare_parameter(spec.name, spec.default, parameter_descriptor(spec)).value)
        if reason:
            raise ParameterError(reason)
        self._wheel_pose = PoseStamped()
        self._wheel_pose.header.frame_id = DEFAULTS['frame_id']
        self._wheel_pose.pose.orientation.w = 1.0
        self._camber = Float64()
        self._contact_drift = Float64()
        self._contact_point = PointStamped()
        self._contact_point.header.frame_id = DEFAULTS['frame_id']
        self._contact_point.point.z = -DEFAULTS['wheel_radius']
        (self._wheel_pose_publisher, self._camber_publisher, self._contact_drift_publisher,
         self._contact_point_publisher) = create_output_publishers(self)
        self.create_subscription(JointState, JOINT_STATES_TOPIC, self._on_joint_state,
                                 input_qos(DEFAULTS['input_qos']))

    def _on_joint_state(self, message):
        self._wheel_pose.header.stamp = message.header.stamp
        self._contact_point.header.stamp = message.header.stamp
        self._wheel_pose_publisher.publish(self._wheel_pose)
        self._camber_publisher.publish(self._camber)
        self._contact_drift_publisher.publish(self._contact_drift)
        self._contact_point_publisher.publish(self._contact_point)


if __name__ == '__main__':
    sys.exit(main(node_class=RelayNode, program='relay_node'))
