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
The raw cost of an rclpy subscription that does nothing: the floor below the relay.

Subscribes to joint_states (sensor_msgs/msg/JointState, the node's input QoS) with a callback
that does nothing and publishes nothing. With the read-only parameter ``raw`` true the
subscription is raw (rclpy hands the callback the serialised bytes: no deserialisation). It
spins on the executor named by its read-only parameter ``executor`` through the node's own
spin(), as the node and the relay do.

Usage: python bench/null_node.py --ros-args -r __ns:=/null -p executor:=events -p raw:=true
"""

import sys

from rcl_interfaces.msg import ParameterDescriptor
from rclpy.node import Node
from sensor_msgs.msg import JointState
from steer_tyre_kinematics.interface import JOINT_STATES_TOPIC
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import ParameterError
from steer_tyre_kinematics.parameters import SPECS
from steer_tyre_kinematics.publishing import input_qos
from steer_tyre_kinematics.publishing import main
from steer_tyre_kinematics.publishing import parameter_descriptor


class NullNode(Node):
    """Takes every JointState input and does nothing with it."""

    def __init__(self):
        super().__init__('steer_tyre_null')
        spec = SPECS['executor']
        reason = spec.reason_to_reject(
            self.declare_parameter(spec.name, spec.default, parameter_descriptor(spec)).value)
        if reason:
            raise ParameterError(reason)
        raw = self.declare_parameter(
            'raw', False, ParameterDescriptor(read_only=True, description='raw subscription')
        ).value
        self.create_subscription(JointState, JOINT_STATES_TOPIC, self._on_joint_state,
                                 input_qos(DEFAULTS['input_qos']), raw=raw)

    def _on_joint_state(self, message):
        pass


if __name__ == '__main__':
    sys.exit(main(None, NullNode, 'null_node'))
