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
The live node and rosbag2: its outputs recorded into a bag, and a steering bag replayed into it.

Bags are written and read with rosbags, as ros2 bag would: recorded messages are the serialised
bytes taken off the wire by raw subscriptions; replayed ones are published as bytes, with /clock
following the bag time.
"""

import time

import numpy as np
import pytest
from rclpy.qos import DurabilityPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from ros_harness import NodeProcess
from ros_harness import RosClient
from ros_harness import WheelOutputs
from rosbags.interfaces import Qos
from rosbags.interfaces import QosDurability
from rosbags.interfaces import QosHistory
from rosbags.interfaces import QosLiveliness
from rosbags.interfaces import QosReliability
from rosbags.interfaces import QosTime
from rosbags.rosbag2 import CompressionFormat
from rosbags.rosbag2 import CompressionMode
from rosbags.rosbag2 import Reader
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer
from rosbags.typesys import get_typestore
from rosbags.typesys import Stores
from rosgraph_msgs.msg import Clock
from steer_tyre_kinematics.bag import command
from steer_tyre_kinematics.bag import conversion
from steer_tyre_kinematics.bag.cdr import ENCODERS
from steer_tyre_kinematics.interface import output_numbers
from steer_tyre_kinematics.interface import OUTPUT_QOS_DEPTH
from steer_tyre_kinematics.interface import OUTPUT_TOPICS
from steer_tyre_kinematics.interface import OUTPUTS
from steer_tyre_kinematics.interface import quantity_indices
from steer_tyre_kinematics.interface import quantity_values
from steer_tyre_kinematics.interface import STEERING_ANGLE_TOPIC
from steer_tyre_kinematics.interface import STEERING_ANGLE_TYPE
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.messages import MESSAGE_TYPES
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import GEOMETRY_PARAMETERS

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
GEOMETRY = KingpinGeometry(**{name: DEFAULTS[name] for name in GEOMETRY_PARAMETERS})
TOLERANCE = 1e-12
WAIT_S = 10.0


class RawRecorder:
    """Raw subscriptions to the node's outputs: (receive time ns, CDR bytes) per topic."""

    def __init__(self, client):
        self.client = client
        self.received = {topic: [] for topic in OUTPUT_TOPICS}
        qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
        self._subscriptions = [
            client.node.create_subscription(
                WheelOutputs.__annotations__[topic], topic,
                lambda data, topic=topic: self._on_message(topic, data), qos, raw=True)
            for topic in OUTPUT_TOPICS]

    def _on_message(self, topic, data):
        self.received[topic].append((self.client.node.get_clock().now().nanoseconds, data))

    def wait_for_publishers(self):
        assert self.client.spin_until(
            lambda: all(s.get_publisher_count() > 0 for s in self._subscriptions), WAIT_S)

    def clear(self):
        for messages in self.received.values():
            messages.clear()

    def wait_for(self, count):
        assert self.client.spin_until(
            lambda: all(len(messages) >= count for messages in self.received.values()), WAIT_S), (
            {topic: len(messages) for topic, messages in self.received.items()})


def rosbags_qos(profile):
    """Return the rosbags Qos of an rclpy QoSProfile, as ros2 bag record stores it."""
    def duration(value):
        seconds, nanoseconds = divmod(value.nanoseconds, 1_000_000_000)
        return QosTime(seconds, nanoseconds)
    return Qos(QosHistory(profile.history.value), profile.depth,
               QosReliability(profile.reliability.value), QosDurability(profile.durability.value),
               duration(profile.deadline), duration(profile.lifespan),
               QosLiveliness(profile.liveliness.value),
               duration(profile.liveliness_lease_duration),
               profile.avoid_ros_namespace_conventions)


def test_record_outputs_into_a_bag(tmp_path):
    angles = np.linspace(-0.6, 0.6, 13)
    with NodeProcess() as process, RosClient() as client:
        recorder = RawRecorder(client)
        client.wait_for_node(process)
        recorder.wait_for_publishers()
        recorder.clear()  # the answers to the harness's probes
        sent_ns = client.node.get_clock().now().nanoseconds
        for delta in angles:
            client.publish_angle(delta)
            client.spin_for(0.01)
        recorder.wait_for(len(angles))
        publishers = {topic: client.node.get_publishers_info_by_topic('/' + topic)
                      for topic in OUTPUT_TOPICS}

        with Writer(tmp_path / 'recorded', version=9, storage_plugin=StoragePlugin.MCAP) as writer:
            for topic, msgtype in OUTPUT_TOPICS.items():
                (publisher,) = publishers[topic]
                assert publisher.qos_profile.reliability == ReliabilityPolicy.RELIABLE
                offered = rosbags_qos(publisher.qos_profile)
                # What steer_tyre_bag records; history and depth are not discoverable.
                assert offered._replace(history=QosHistory.KEEP_LAST,
                                        depth=OUTPUT_QOS_DEPTH) == conversion.OUTPUT_QOS
                connection = writer.add_connection('/' + topic, msgtype, typestore=TYPESTORE,
                                                   offered_qos_profiles=[offered])
                for timestamp, data in recorder.received[topic]:
                    writer.write(connection, timestamp, data)
        assert process.stop() == 0

    with Reader(tmp_path / 'recorded') as reader:
        for connection in reader.connections:
            (qos,) = connection.ext.offered_qos_profiles
            assert qos.reliability == QosReliability.RELIABLE
            assert qos.durability == QosDurability.VOLATILE
        recorded = {topic: [] for topic in OUTPUT_TOPICS}
        for connection, timestamp, data in reader.messages():
            recorded[connection.topic[1:]].append((timestamp, data))

    assert {topic: len(messages) for topic, messages in recorded.items()} == {
        topic: len(angles) for topic in OUTPUT_TOPICS}
    for index, delta in enumerate(angles):
        values = quantity_values(GEOMETRY, solve(GEOMETRY, float(delta)),
                                 (0.0, 0.0, DEFAULTS['vertical_load']))
        stamps = set()
        for output in OUTPUTS:
            receive_time, data = recorded[output.topic][index]
            message = TYPESTORE.deserialize_cdr(data, output.msgtype)
            numbers = MESSAGE_TYPES[output.msgtype].read(message)
            np.testing.assert_allclose(numbers, output_numbers(output, values), rtol=0,
                                       atol=TOLERANCE, err_msg=output.topic)
            sec = nanosec = 0
            if hasattr(message, 'header'):
                sec, nanosec = message.header.stamp.sec, message.header.stamp.nanosec
                assert sent_ns <= sec * 1_000_000_000 + nanosec <= receive_time
                assert message.header.frame_id == DEFAULTS['frame_id']
                stamps.add((sec, nanosec))
            # The tool's encoder, given the node's numbers, gives the wire's bytes.
            remaining = iter(numbers)
            quantities = [np.array([[next(remaining) for _ in range(np.size(values[position]))]])
                          for position in quantity_indices(output)]
            encoded = ENCODERS[output.msgtype]([sec], [nanosec], DEFAULTS['frame_id'], *(
                quantity if quantity.size > 1 else quantity[0] for quantity in quantities))
            assert encoded[0].tobytes() == bytes(data), output.topic
        assert len(stamps) == 1, 'one header stamp for all outputs of an input'


def steering_bag(path, angles, start_ns, seed=4):
    """
    Write Float64 angles, rad, 40 to 60 ms apart from start_ns; return the bag times.

    Its chunks are zstd-compressed (CompressionMode.STORAGE): the replay reads a compressed bag.
    """
    rng = np.random.default_rng(seed)
    times = (start_ns + np.concatenate(([0], np.cumsum(
        rng.integers(40_000_000, 60_000_000, len(angles) - 1))))).tolist()
    writer = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
    writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
    with writer:
        connection = writer.add_connection('/' + STEERING_ANGLE_TOPIC, STEERING_ANGLE_TYPE,
                                           typestore=TYPESTORE)
        for timestamp, delta in zip(times, angles):
            writer.write(connection, timestamp, TYPESTORE.serialize_cdr(
                TYPESTORE.types[STEERING_ANGLE_TYPE](data=float(delta)), STEERING_ANGLE_TYPE))
    return times


def test_replay_a_steering_bag_with_sim_time(tmp_path, capsys):
    angles = np.random.default_rng(5).uniform(-0.7, 0.7, 20)
    # Bag times far from the wall clock, so a stamp from the system clock cannot pass.
    times = steering_bag(tmp_path / 'steering', angles, start_ns=1_000_000_123_456_789)
    with NodeProcess(parameters={'use_sim_time': True}) as process, RosClient() as client:
        clock = client.node.create_publisher(
            Clock, '/clock', QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                                        durability=DurabilityPolicy.VOLATILE))
        steering = client.angle_publisher
        recorder = RawRecorder(client)
        client.wait_for_node(process)
        recorder.wait_for_publishers()
        recorder.clear()  # the answers to the harness's probes
        assert client.spin_until(lambda: clock.get_subscription_count() > 0
                                 and steering.get_subscription_count() > 0, WAIT_S)

        def publish_clock(nanoseconds):
            message = Clock()
            message.clock.sec, message.clock.nanosec = divmod(nanoseconds, 1_000_000_000)
            clock.publish(message)

        with Reader(tmp_path / 'steering') as reader:
            start_wall = time.monotonic()
            for played, (_, timestamp, data) in enumerate(reader.messages(), start=1):
                # At the message's time /clock moves to its bag time, then the message is
                # played as bytes. Its answer is awaited before /clock moves on: on 2 busy
                # cores one can take longer than the 40 ms to the next message.
                client.spin_until(
                    lambda: time.monotonic() - start_wall >= (timestamp - times[0]) / 1e9, 1.0)
                publish_clock(timestamp)
                client.spin_for(0.01)
                steering.publish(bytes(data))
                assert client.spin_until(lambda: min(client.pending().values()) >= played,
                                         WAIT_S)
        outputs = client.collect(len(angles), timeout=WAIT_S)
        recorder.wait_for(len(angles))
        assert process.stop() == 0

    for delta, timestamp, output in zip(angles, times, outputs):
        for header in (output.wheel_pose.header, output.contact_point.header):
            assert (header.stamp.sec, header.stamp.nanosec) == divmod(timestamp, 1_000_000_000)
        assert output.camber.data == pytest.approx(solve(GEOMETRY, float(delta)).camber,
                                                   abs=TOLERANCE)

    # The offline tool on the same bag gives what the node published.
    assert command.main([str(tmp_path / 'steering'), str(tmp_path / 'offline')]) == 0
    capsys.readouterr()
    with Reader(tmp_path / 'offline') as reader:
        offline = [bytes(data) for _, _, data in reader.messages()]
    count = len(OUTPUTS)
    assert len(offline) == count * len(outputs)
    for index in range(len(outputs)):
        # What the node published, every output: the same stamps (the bag times), frame and
        # layout; the same numbers to round-off, as the node solves with math's sin and cos and
        # the tool with numpy's (which differ by an ulp on some CPUs).
        for output, data in zip(OUTPUTS, offline[count * index:count * (index + 1)]):
            live = recorder.received[output.topic][index][1]
            assert len(data) == len(live)
            written = TYPESTORE.deserialize_cdr(data, output.msgtype)
            published = TYPESTORE.deserialize_cdr(live, output.msgtype)
            read = MESSAGE_TYPES[output.msgtype].read
            np.testing.assert_allclose(read(written), read(published), rtol=0, atol=TOLERANCE)
            if hasattr(written, 'header'):
                assert written.header == published.header
