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
A dynamic TF broadcaster without tf2_ros: tf2_msgs/msg/TFMessage bytes on /tf.

It offers what tf2_ros's TransformBroadcaster offers (RELIABLE, VOLATILE, KEEP_LAST), so TF
listeners and ros2 bag record treat it as one, with the outputs' depth (interface.TF_QOS_DEPTH)
instead of the broadcaster's 100. Each publish()
sends one message of every transform of its frames, as messages.tf_message_encoder encodes it.
"""

from rclpy.qos import DurabilityPolicy
from rclpy.qos import HistoryPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from tf2_msgs.msg import TFMessage

from .interface import TF_QOS_DEPTH
from .interface import TF_TOPIC
from .messages import tf_message_encoder

TF_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=TF_QOS_DEPTH,
                    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)


class TfPublisher:
    """
    Publishes the transforms of a fixed list of frame pairs on /tf, one TFMessage per call.

    frames: (parent, child) frame ids, e.g. tf_frames.wheel_frames(frame_id, child_frame_id),
    or several wheels' concatenated; set_frames() replaces them.
    """

    def __init__(self, node, frames):
        self._node = node
        self._publisher = node.create_publisher(TFMessage, TF_TOPIC, TF_QOS)
        self.set_frames(frames)

    def set_frames(self, frames):
        """Publish the transforms of these (parent, child) frame ids from now on."""
        self.frames = tuple(frames)
        self._encode = tf_message_encoder(self.frames)

    def publish(self, sec, nanosec, transforms):
        """Publish one (translation, rotation) per frame pair, all stamped (sec, nanosec)."""
        self._publisher.publish(self._encode(sec, nanosec, transforms))

    def destroy(self):
        """Destroy the /tf publisher."""
        self._node.destroy_publisher(self._publisher)
