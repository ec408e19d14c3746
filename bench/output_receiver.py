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
Benchmark receiver: the arrival time of every output of the node (or of its relay floor).

Subscribes raw (no deserialisation) to the four output topics under NAMESPACE with a deep
reliable queue, so that it is not the bottleneck, on rclpy's EventsExecutor. Prints 'ready' once
every topic has a publisher; on SIGINT writes a JSON file: for wheel_pose and contact_point the
header stamps and wall-clock arrival times (ns), for camber and contact_drift the counts.

Usage: python bench/output_receiver.py NAMESPACE OUTPUT_JSON
"""

import json
import struct
import sys
import time

from geometry_msgs.msg import PointStamped
from geometry_msgs.msg import PoseStamped
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from std_msgs.msg import Float64
from steer_tyre_kinematics.interface import CAMBER_TOPIC
from steer_tyre_kinematics.interface import CONTACT_DRIFT_TOPIC
from steer_tyre_kinematics.interface import CONTACT_POINT_TOPIC
from steer_tyre_kinematics.interface import WHEEL_POSE_TOPIC

QUEUE_DEPTH = 10000
# CDR: a 4-byte encapsulation header, then header.stamp as int32 sec, uint32 nanosec.
STAMP = struct.Struct('<iI')


class OutputReceiver(Node):
    """Records stamps and arrival times of the stamped outputs and counts the others."""

    def __init__(self, namespace):
        super().__init__('output_receiver', namespace=namespace)
        qos = QoSProfile(depth=QUEUE_DEPTH, reliability=ReliabilityPolicy.RELIABLE)
        self.arrivals = {WHEEL_POSE_TOPIC: [], CONTACT_POINT_TOPIC: []}
        self.counts = {CAMBER_TOPIC: 0, CONTACT_DRIFT_TOPIC: 0}
        self.subscriptions_by_topic = {
            topic: self.create_subscription(
                message_type, topic, self._stamped_callback(topic) if topic in self.arrivals
                else self._counting_callback(topic), qos, raw=True)
            for topic, message_type in ((WHEEL_POSE_TOPIC, PoseStamped),
                                        (CAMBER_TOPIC, Float64),
                                        (CONTACT_DRIFT_TOPIC, Float64),
                                        (CONTACT_POINT_TOPIC, PointStamped))}

    def _stamped_callback(self, topic):
        append = self.arrivals[topic].append

        def record(data):
            arrival = time.time_ns()
            sec, nanosec = STAMP.unpack_from(data, 4)
            append((sec * 1_000_000_000 + nanosec, arrival))
        return record

    def _counting_callback(self, topic):
        def count(data):
            self.counts[topic] += 1
        return count

    def ready(self):
        """Return whether every output topic has a publisher."""
        return all(subscription.get_publisher_count() > 0
                   for subscription in self.subscriptions_by_topic.values())


def main():
    """Receive until SIGINT, then write the record."""
    namespace, output_path = sys.argv[1], sys.argv[2]
    rclpy.init()
    node = OutputReceiver(namespace)
    executor = EventsExecutor()
    executor.add_node(node)
    try:
        while not node.ready():
            executor.spin_once(timeout_sec=0.05)
        print('ready', flush=True)
        while rclpy.ok():
            executor.spin_once(timeout_sec=1.0)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    with open(output_path, 'w', encoding='utf-8') as stream:
        json.dump({'arrivals': node.arrivals, 'counts': node.counts}, stream)
    executor.shutdown()
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
