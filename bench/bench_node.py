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
Time steer_tyre_node: its per-message work in process, and answers per second over DDS.

DDS stays on this machine (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST) on ROS_DOMAIN_ID 63 unless
the environment names another domain.
"""

import os
import sys
import time

os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.pop('ROS_LOCALHOST_ONLY', None)
os.environ.setdefault('ROS_DOMAIN_ID', '63')

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'test'))

import rclpy  # noqa: E402
from ros_harness import NodeProcess  # noqa: E402
from ros_harness import RosClient  # noqa: E402
from std_msgs.msg import Float64  # noqa: E402
from steer_tyre_kinematics.node import SteerTyreNode  # noqa: E402

CALLBACK_MESSAGES = 20000
ROUND_TRIP_MESSAGES = 2000
IN_FLIGHT = 10


def time_callback():
    """Return the node's own work per Float64 input, s: solve, fill and publish four messages."""
    rclpy.init()
    node = SteerTyreNode()
    messages = [Float64(data=-0.7 + 1.4 * i / CALLBACK_MESSAGES) for i in range(CALLBACK_MESSAGES)]
    start = time.perf_counter()
    for message in messages:
        node._on_steering_angle(message)
    seconds = time.perf_counter() - start
    node.destroy_node()
    rclpy.try_shutdown()
    return seconds / CALLBACK_MESSAGES


def time_round_trips():
    """Return answered inputs per second with IN_FLIGHT inputs outstanding, node in its process."""
    with NodeProcess() as process, RosClient() as client:
        client.wait_for_node(process)
        start = time.perf_counter()
        for first in range(0, ROUND_TRIP_MESSAGES, IN_FLIGHT):
            for i in range(first, first + IN_FLIGHT):
                client.publish_angle(-0.7 + 1.4 * i / ROUND_TRIP_MESSAGES)
            client.collect(IN_FLIGHT)
        seconds = time.perf_counter() - start
        process.stop()
    return ROUND_TRIP_MESSAGES / seconds


def main():
    print(f'node callback, in process: {time_callback() * 1e6:.1f} us per Float64 input '
          f'(solve + four publishes, no subscriber, {CALLBACK_MESSAGES} inputs)')
    print(f'over DDS, node in its own process: {time_round_trips():.0f} inputs answered per '
          f'second ({ROUND_TRIP_MESSAGES} inputs, {IN_FLIGHT} in flight, all four outputs each)')


if __name__ == '__main__':
    main()
