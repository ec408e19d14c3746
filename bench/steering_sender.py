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
Benchmark sender: JointState steering inputs at a fixed rate, each stamped with its send time.

Publishes sensor_msgs/msg/JointState on NAMESPACE/joint_states with the node's input QoS, joint
``steer``, header stamp = wall-clock send time (CLOCK_REALTIME, as the receiver's arrival
times). No executor: a deadline loop sleeps until the next send time; when it has fallen behind
it sends without sleeping until it is back on time, so the mean rate is the one asked for.
Before it exits it waits until the subscriber has acknowledged every input (at most
ACK_TIMEOUT_S, 10 s by default: Fast DDS's heartbeat, which the last acknowledgement waits for,
comes every 3 s, so a short trial spends most of its time here). Prints 'sending' when
it starts, then one JSON line: inputs sent, the seconds sending took, its own CPU time, and
whether every input was acknowledged. With STAMPS_JSON it writes there the send stamps (ns), in
order, to time outputs without a header by their order.

Usage: python bench/steering_sender.py NAMESPACE RATE_HZ DURATION_S [STAMPS_JSON [ACK_TIMEOUT_S]]
"""

import json
import math
import sys
import time

import rclpy
from rclpy.duration import Duration
from rclpy.node import Node
from sensor_msgs.msg import JointState
from steer_tyre_kinematics.interface import JOINT_STATES_TOPIC
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.publishing import input_qos

JOINT = 'steer'
DISCOVERY_TIMEOUT_S = 20.0
# After the subscriber is seen, let the reliable writer-reader handshake finish.
SETTLE_S = 0.5
# After the last send, wait at most this long for the subscriber to acknowledge every input:
# a process that exits at once takes its undelivered samples with it.
ACK_TIMEOUT_S = 10.0


def main():
    """Send the inputs; exit 1 if no subscriber appears."""
    namespace, rate, duration = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
    rclpy.init()
    node = Node('steering_sender', namespace=namespace)
    publisher = node.create_publisher(JointState, JOINT_STATES_TOPIC,
                                      input_qos(DEFAULTS['input_qos']))
    deadline = time.monotonic() + DISCOVERY_TIMEOUT_S
    while publisher.get_subscription_count() < 1:
        if time.monotonic() > deadline:
            print('steering_sender: no subscriber on '
                  f'{publisher.topic_name}', file=sys.stderr)
            return 1
        time.sleep(0.05)
    time.sleep(SETTLE_S)

    message = JointState(name=[JOINT], position=[0.0])
    stamp = message.header.stamp
    count = int(round(rate * duration))
    stamps = []
    print('sending', flush=True)
    cpu_start, start = time.process_time(), time.perf_counter()
    for index in range(count):
        message.position[0] = 0.6 * math.sin(index * 1e-3)
        now_ns = time.time_ns()
        stamp.sec, stamp.nanosec = divmod(now_ns, 1_000_000_000)
        publisher.publish(message)
        stamps.append(now_ns)
        pause = start + (index + 1) / rate - time.perf_counter()
        if pause > 0.0:
            time.sleep(pause)
    seconds = time.perf_counter() - start
    cpu_s = time.process_time() - cpu_start
    ack_timeout = float(sys.argv[5]) if len(sys.argv) > 5 else ACK_TIMEOUT_S
    acked = publisher.wait_for_all_acked(Duration(seconds=ack_timeout))
    if len(sys.argv) > 4:
        with open(sys.argv[4], 'w', encoding='utf-8') as stream:
            json.dump(stamps, stream)
    print(json.dumps({'sent': count, 'seconds': seconds, 'cpu_s': cpu_s, 'acked': acked}),
          flush=True)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
