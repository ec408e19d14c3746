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
The steering joints' positions on joint_states, for robot_state_publisher: JointState bytes.

One sensor_msgs/msg/JointState per valid input, stamped as the outputs, named after the URDF's
steering joints (or the parameters naming them), each position the joint's q = sign delta
(urdf.UrdfWheel.joint_sign: -1 where the URDF axis points down), velocity and effort empty.
Reliable and volatile with the outputs' history, relative (``joint_states``, remappable), as
messages.joint_state_encoder encodes it.
"""

from sensor_msgs.msg import JointState

from .interface import JOINT_STATES_TOPIC
from .messages import joint_state_encoder


class JointStatePublisher:
    """
    Publishes one JointState per call: fixed joint names, each q = sign delta.

    node: the rclpy Node; names: the joint names, in order; signs: each joint's q per delta
    (+1.0 or -1.0); qos: the outputs' QoSProfile. set_joints() replaces names and signs.
    """

    def __init__(self, node, names, signs, qos):
        self._node = node
        self._publisher = node.create_publisher(JointState, JOINT_STATES_TOPIC, qos)
        # The rcl handle's own publish, as publishing.OutputPublishers calls it: the node's one
        # thread destroys the publisher only in destroy().
        self._publish_raw = self._publisher.handle.publish_raw
        self.set_joints(names, signs)

    def set_joints(self, names, signs):
        """Publish these joints from now on; signs: q per delta of each."""
        self.names, self.signs = tuple(names), tuple(signs)
        self._encode = joint_state_encoder(self.names)

    def publish(self, sec, nanosec, deltas):
        """Publish the joints' positions q = sign delta of the steering angles deltas (rad)."""
        self._publish_raw(self._encode(
            sec, nanosec, [sign * delta for sign, delta in zip(self.signs, deltas)]))

    @property
    def topic_name(self):
        """Return the publisher's resolved topic name."""
        return self._publisher.topic_name

    def destroy(self):
        """Destroy the joint_states publisher."""
        self._node.destroy_publisher(self._publisher)
