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
from rosbags.rosbag2 import Reader
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer
from rosbags.typesys import get_typestore
from rosbags.typesys import Stores
from rosgraph_msgs.msg import Clock
from steer_tyre_kinematics import bag
from steer_tyre_kinematics.interface import OUTPUT_QOS_DEPTH
from steer_tyre_kinematics.interface import OUTPUT_TOPICS
from steer_tyre_kinematics.interface import STEERING_ANGLE_TOPIC
from steer_tyre_kinematics.interface import STEERING_ANGLE_TYPE
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import GEOMETRY_PARAMETERS

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
GEOMETRY = KingpinGeometry(**{name: DEFAULTS[name] for name in GEOMETRY_PARAMETERS})
TOLERANCE = 1e-12
WAIT_S = 10.0


class RawRecorder:
    """Raw subscriptions to the node's four outputs: (receive time ns, CDR bytes) per topic."""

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
                                        depth=OUTPUT_QOS_DEPTH) == bag.OUTPUT_QOS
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
        state = solve(GEOMETRY, float(delta))
        pose_time, pose_data = recorded['wheel_pose'][index]
        pose = TYPESTORE.deserialize_cdr(pose_data, OUTPUT_TOPICS['wheel_pose'])
        stamp = pose.header.stamp
        assert sent_ns <= stamp.sec * 1_000_000_000 + stamp.nanosec <= pose_time
        assert pose.header.frame_id == DEFAULTS['frame_id']
        position, orientation = pose.pose.position, pose.pose.orientation
        np.testing.assert_allclose([position.x, position.y, position.z], state.wheel_center,
                                   rtol=0, atol=TOLERANCE)
        np.testing.assert_allclose([orientation.x, orientation.y, orientation.z, orientation.w],
                                   state.quaternion, rtol=0, atol=TOLERANCE)
        camber = TYPESTORE.deserialize_cdr(recorded['camber'][index][1], STEERING_ANGLE_TYPE)
        drift = TYPESTORE.deserialize_cdr(recorded['contact_drift'][index][1],
                                          STEERING_ANGLE_TYPE)
        assert camber.data == pytest.approx(state.camber, abs=TOLERANCE)
        assert drift.data == pytest.approx(state.contact_drift, abs=TOLERANCE)
        point = TYPESTORE.deserialize_cdr(recorded['contact_point'][index][1],
                                          OUTPUT_TOPICS['contact_point'])
        assert (point.header.stamp.sec, point.header.stamp.nanosec) == (stamp.sec,
                                                                        stamp.nanosec)
        np.testing.assert_allclose([point.point.x, point.point.y, point.point.z],
                                   state.contact_point, rtol=0, atol=TOLERANCE)

        # The offline tool's serialisation, given the node's values, is the wire's bytes.
        assert bag.cdr_pose_stamped(
            [stamp.sec], [stamp.nanosec], pose.header.frame_id,
            [[position.x, position.y, position.z]],
            [[orientation.x, orientation.y, orientation.z, orientation.w]])[0].tobytes() == (
            bytes(pose_data))
        assert bag.cdr_float64([camber.data])[0].tobytes() == bytes(recorded['camber'][index][1])


def steering_bag(path, angles, start_ns, seed=4):
    """Write Float64 angles, rad, 40 to 60 ms apart from start_ns; return the bag times."""
    rng = np.random.default_rng(seed)
    times = (start_ns + np.concatenate(([0], np.cumsum(
        rng.integers(40_000_000, 60_000_000, len(angles) - 1))))).tolist()
    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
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
        client.wait_for_node(process)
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
        assert process.stop() == 0

    for delta, timestamp, output in zip(angles, times, outputs):
        for header in (output.wheel_pose.header, output.contact_point.header):
            assert (header.stamp.sec, header.stamp.nanosec) == divmod(timestamp, 1_000_000_000)
        assert output.camber.data == pytest.approx(solve(GEOMETRY, float(delta)).camber,
                                                   abs=TOLERANCE)

    # The offline tool on the same bag gives what the node published.
    assert bag.main([str(tmp_path / 'steering'), str(tmp_path / 'offline')]) == 0
    capsys.readouterr()
    with Reader(tmp_path / 'offline') as reader:
        offline = [TYPESTORE.deserialize_cdr(data, connection.msgtype)
                   for connection, _, data in reader.messages()]
    assert len(offline) == 4 * len(outputs)
    for index, output in enumerate(outputs):
        pose, camber, drift, point = offline[4 * index:4 * index + 4]
        assert (pose.header.stamp.sec, pose.header.stamp.nanosec) == (
            output.wheel_pose.header.stamp.sec, output.wheel_pose.header.stamp.nanosec)
        assert pose.header.frame_id == output.wheel_pose.header.frame_id
        live = output.wheel_pose.pose
        np.testing.assert_allclose(
            [pose.pose.position.x, pose.pose.position.y, pose.pose.position.z,
             pose.pose.orientation.x, pose.pose.orientation.y, pose.pose.orientation.z,
             pose.pose.orientation.w],
            [live.position.x, live.position.y, live.position.z, live.orientation.x,
             live.orientation.y, live.orientation.z, live.orientation.w], rtol=0, atol=TOLERANCE)
        assert camber.data == pytest.approx(output.camber.data, abs=TOLERANCE)
        assert drift.data == pytest.approx(output.contact_drift.data, abs=TOLERANCE)
        np.testing.assert_allclose(
            [point.point.x, point.point.y, point.point.z],
            [output.contact_point.point.x, output.contact_point.point.y,
             output.contact_point.point.z], rtol=0, atol=TOLERANCE)
