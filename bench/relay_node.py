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
the node's output types, in the node's order (interface.OUTPUTS), with its output QoS:
fixed content, except the header stamps, copied from the input as the node copies them, so that
the same harness can time it. It spins on the executor named by its read-only parameter
``executor`` through the node's own spin(); it does not look up a joint or solve anything.

Usage: python bench/relay_node.py --ros-args -r __ns:=/relay -p executor:=events
"""

import sys

from rclpy.node import Node
from sensor_msgs.msg import JointState
from steer_tyre_kinematics.interface import JOINT_STATES_TOPIC
from steer_tyre_kinematics.interface import OUTPUTS
from steer_tyre_kinematics.interface import QUANTITIES
from steer_tyre_kinematics.messages import message_class
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import ParameterError
from steer_tyre_kinematics.parameters import SPECS
from steer_tyre_kinematics.publishing import input_qos
from steer_tyre_kinematics.publishing import main
from steer_tyre_kinematics.publishing import OutputPublishers
from steer_tyre_kinematics.publishing import parameter_descriptor


class RelayNode(Node):
    """Republishes fixed wheel outputs, stamped as its JointState input, for each input."""

    def __init__(self):
        super().__init__('steer_tyre_relay')
        spec = SPECS['executor']
        reason = spec.reason_to_reject(
            self.declare_parameter(spec.name, spec.default, parameter_descriptor(spec)).value)
        if reason:
            raise ParameterError(reason)
        publishers = OutputPublishers(self, OUTPUTS, QUANTITIES).publishers
        self._outputs = [(publisher, message_class(output)()) for output, publisher in
                         zip(OUTPUTS, publishers, strict=True)]
        self._headers = [message.header for _, message in self._outputs
                         if hasattr(message, 'header')]
        for header in self._headers:
            header.frame_id = DEFAULTS['frame_id']
        self.create_subscription(JointState, JOINT_STATES_TOPIC, self._on_joint_state,
                                 input_qos(DEFAULTS['input_qos']))

    def _on_joint_state(self, message):
        for header in self._headers:
            header.stamp = message.header.stamp
        for publisher, output in self._outputs:
            publisher.publish(output)


if __name__ == '__main__':
    sys.exit(main(None, RelayNode, 'relay_node'))
