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
Publish steering angles on NAMESPACE/TOPIC as fast as one process can, for SECONDS.

Usage: python flooder.py NAMESPACE SECONDS [TOPIC], TOPIC steering_angle by default (the axle
node's steering_wheel_angle, say). Waits until the topic has a subscriber, prints
'flooding' when it starts and the number of messages published when it ends (or on SIGINT).
The angles sweep -0.5 to 0.5 rad; publishing is best-effort as fast as rclpy allows (reliable
QoS of depth 100, so the publisher blocks only as DDS flow control does).
"""

import sys
import time

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from std_msgs.msg import Float64


def main():
    """Flood, then print the count."""
    namespace, seconds = sys.argv[1], float(sys.argv[2])
    topic = sys.argv[3] if len(sys.argv) > 3 else 'steering_angle'
    rclpy.init()
    node = rclpy.create_node('flooder', namespace=namespace)
    publisher = node.create_publisher(
        Float64, topic, QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE))
    count = 0
    try:
        while publisher.get_subscription_count() == 0:
            time.sleep(0.05)
        time.sleep(0.5)
        print('flooding', flush=True)
        message = Float64()
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            message.data = (count % 1000) / 1000.0 - 0.5
            publisher.publish(message)
            count += 1
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        print(count, flush=True)
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
