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
Benchmark sender: steering inputs at a fixed rate, JointStates stamped with their send time.

Publishes on NAMESPACE/INPUT with the node's input QoS: on joint_states (the default)
sensor_msgs/msg/JointState, joint ``steer``, header stamp = wall-clock send time
(CLOCK_REALTIME, as the receiver's arrival times); on steering_angle std_msgs/msg/Float64, which
has no stamp (the node stamps its outputs by its clock). No executor: a deadline loop sleeps
until the next send time; when it has fallen behind it sends without sleeping until it is back
on time, so the mean rate is the one asked for.
Before it exits it waits until the subscriber has acknowledged every input (at most
ACK_TIMEOUT_S, 10 s by default: Fast DDS's heartbeat, which the last acknowledgement waits for,
comes every 3 s, so a short trial spends most of its time here). Prints 'sending' when
it starts, then one JSON line: inputs sent, the seconds sending took, its own CPU time, and
whether every input was acknowledged. With STAMPS_JSON it writes there the send stamps (ns), in
order, to time outputs by their order.

Usage: python bench/steering_sender.py NAMESPACE RATE_HZ DURATION_S [STAMPS_JSON [ACK_TIMEOUT_S
[INPUT]]]
"""

import json
import math
import sys
import time

import rclpy
from rclpy.duration import Duration
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64
from steer_tyre_kinematics.interface import JOINT_STATES_TOPIC
from steer_tyre_kinematics.interface import STEERING_ANGLE_TOPIC
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.publishing import input_qos

JOINT = 'steer'
DISCOVERY_TIMEOUT_S = 20.0
# After the subscriber is seen, let the reliable writer-reader handshake finish.
SETTLE_S = 0.5
# After the last send, wait at most this long for the subscriber to acknowledge every input:
# a process that exits at once takes its undelivered samples with it.
ACK_TIMEOUT_S = 10.0
# The input topics it can send on and their message types.
INPUT_TYPES = {JOINT_STATES_TOPIC: JointState, STEERING_ANGLE_TOPIC: Float64}


def main():
    """Send the inputs; exit 1 if no subscriber appears."""
    namespace, rate, duration = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
    rclpy.init()
    topic = sys.argv[6] if len(sys.argv) > 6 else JOINT_STATES_TOPIC
    node = Node('steering_sender', namespace=namespace)
    publisher = node.create_publisher(INPUT_TYPES[topic], topic,
                                      input_qos(DEFAULTS['input_qos']))
    deadline = time.monotonic() + DISCOVERY_TIMEOUT_S
    while publisher.get_subscription_count() < 1:
        if time.monotonic() > deadline:
            print('steering_sender: no subscriber on '
                  f'{publisher.topic_name}', file=sys.stderr)
            return 1
        time.sleep(0.05)
    time.sleep(SETTLE_S)

    joint_state = topic == JOINT_STATES_TOPIC
    message = JointState(name=[JOINT], position=[0.0]) if joint_state else Float64()
    stamp = message.header.stamp if joint_state else None
    count = int(round(rate * duration))
    stamps = []
    print('sending', flush=True)
    cpu_start, start = time.process_time(), time.perf_counter()
    for index in range(count):
        angle = 0.6 * math.sin(index * 1e-3)
        now_ns = time.time_ns()
        if joint_state:
            message.position[0] = angle
            stamp.sec, stamp.nanosec = divmod(now_ns, 1_000_000_000)
        else:
            message.data = angle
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
