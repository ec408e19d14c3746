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
Time what /tf adds to the node's work per input, in process (no DDS reader, no executor).

The node's own per-input path, SteerTyreNode._publish_stamped (solve, the outputs nobody
subscribes to skipped, the latest state kept), with tf_child_frame empty and set, alternating
within each repetition; and the parts /tf adds: the two transforms of the state
(tf_frames.wheel_transforms, the contact frame's pose), their TFMessage bytes
(messages.tf_message_encoder) and the publish of those bytes with no reader. Medians of the
repetitions, µs per input.

    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST ROS_DOMAIN_ID=<private> python bench/bench_tf.py
"""

import argparse
import statistics
import time

import rclpy
from rclpy.parameter import Parameter
from steer_tyre_kinematics.kinematics import solve_float
from steer_tyre_kinematics.messages import tf_message_encoder
from steer_tyre_kinematics.node import SteerTyreNode
from steer_tyre_kinematics.tf_frames import wheel_frames
from steer_tyre_kinematics.tf_frames import wheel_transforms
from steer_tyre_kinematics.tf_publisher import TfPublisher

CHILD = 'front_left_wheel'


def per_call_us(function, arguments):
    """Return the wall time per call, µs, of function(*a) for each a in arguments."""
    start = time.perf_counter()
    for argument in arguments:
        function(*argument)
    return (time.perf_counter() - start) / len(arguments) * 1e6


def measure(repeats=7, inputs=20_000):
    """Return {case: median µs per input} of the cases in the module docstring."""
    rclpy.init()
    node = SteerTyreNode()
    try:
        angles = [(-0.6 + 1.2 * index / inputs, 1_700_000_000, index) for index in
                  range(inputs)]
        geometry = node._geometry
        states = [(solve_float(geometry, angle),) for angle, _, _ in angles]
        transforms = [(1_700_000_000, 0, wheel_transforms(state)) for (state,) in states]
        frames = wheel_frames(node.get_parameter('frame_id').value, CHILD)
        encode = tf_message_encoder(frames)
        publisher = TfPublisher(node, frames)

        def set_tf(child):
            node.set_parameters([Parameter('tf_child_frame', value=child)])
        cases = {
            'node, tf_child_frame empty': (lambda: set_tf(''), node._publish_stamped, angles),
            'node, tf_child_frame set': (lambda: set_tf(CHILD), node._publish_stamped, angles),
            'wheel_transforms': (None, wheel_transforms, states),
            'tf_message_encoder': (None, encode, transforms),
            'TfPublisher.publish (encoding too), no reader': (None, publisher.publish,
                                                              transforms),
        }
        samples = {case: [] for case in cases}
        for _ in range(repeats):
            for case, (prepare, function, arguments) in cases.items():
                if prepare is not None:
                    prepare()
                samples[case].append(per_call_us(function, arguments))
        publisher.destroy()
        return {case: statistics.median(values) for case, values in samples.items()}
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def main():
    """Print the figures of measure()."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0].strip())
    parser.add_argument('--repeats', type=int, default=7)
    parser.add_argument('--inputs', type=int, default=20_000)
    arguments = parser.parse_args()
    figures = measure(arguments.repeats, arguments.inputs)
    for case, microseconds in figures.items():
        print(f'{case:46s} {microseconds:8.2f} µs per input')
    added = figures['node, tf_child_frame set'] - figures['node, tf_child_frame empty']
    print(f'{"/tf adds to the node":46s} {added:8.2f} µs per input')


if __name__ == '__main__':
    main()
