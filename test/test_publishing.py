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

"""OutputPublishers: which outputs it writes, and when it asks for their subscriber counts."""

from steer_tyre_kinematics import publishing
from steer_tyre_kinematics.interface import OUTPUTS
from steer_tyre_kinematics.interface import QUANTITIES
from steer_tyre_kinematics.interface import quantity_values
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import solve_float

PERIOD_NS = publishing.SUBSCRIBER_COUNT_PERIOD_NS


class FakeHandle:
    """A publisher's rcl handle: a subscriber count to report, the bytes it was given."""

    def __init__(self):
        self.subscribers = 0
        self.count_calls = 0
        self.published = []

    def get_subscription_count(self):
        self.count_calls += 1
        return self.subscribers

    def publish_raw(self, data):
        self.published.append(data)


class FakeNode:
    """Creates and destroys FakePublishers by topic."""

    def __init__(self):
        self.handles = {}

    def create_publisher(self, message_class, topic, qos):
        self.handles[topic] = FakeHandle()
        return type('FakePublisher', (), {'handle': self.handles[topic]})()

    def destroy_publisher(self, publisher):
        pass


def values():
    """Return a values tuple over QUANTITIES: the wheel's outputs at delta = 0.1 rad."""
    geometry = KingpinGeometry(-0.087, 0.227, 0.03, -0.02, 0.3)
    return quantity_values(geometry, solve_float(geometry, 0.1), (0.0, 0.0, 4000.0))


def publish(outputs, sec, nanosec, values, frame_id, now_ns):
    """Write one input's outputs as a node does: refresh, then publish."""
    outputs.refresh(frame_id, now_ns)
    outputs.publish(sec, nanosec, values)


def test_counts_are_asked_once_a_period_and_only_subscribed_outputs_written():
    node, clock = FakeNode(), [1_000_000_000]
    outputs = publishing.OutputPublishers(node, OUTPUTS, QUANTITIES)
    first, second = (node.handles[output.topic] for output in OUTPUTS[:2])
    first.subscribers = 1
    state = values()
    publish(outputs, 1, 2, state, 'wheel_body', clock[0])
    assert [handle.count_calls for handle in node.handles.values()] == [1] * len(OUTPUTS)
    assert len(first.published) == 1 and not second.published
    # A subscriber that appears within the period is not asked about: its output waits.
    second.subscribers = 1
    clock[0] += PERIOD_NS - 1
    publish(outputs, 1, 3, state, 'wheel_body', clock[0])
    assert first.count_calls == 1 and len(first.published) == 2 and not second.published
    clock[0] += 1
    publish(outputs, 1, 4, state, 'wheel_body', clock[0])
    assert first.count_calls == second.count_calls == 2
    assert len(first.published) == 3 and len(second.published) == 1
    # A new frame_id builds the encoders again and asks again.
    publish(outputs, 1, 5, state, 'other', clock[0])
    assert first.count_calls == 3 and len(second.published) == 2


def test_read_names_the_quantities_of_the_subscribed_outputs_as_counted():
    node, clock = FakeNode(), [1_000_000_000]
    outputs = publishing.OutputPublishers(node, OUTPUTS, QUANTITIES)
    assert outputs.read == frozenset()
    outputs.refresh('wheel_body', clock[0])
    assert outputs.read == frozenset()
    by_topic = {output.topic: output for output in OUTPUTS}
    node.handles['wheel_pose'].subscribers = node.handles['camber'].subscribers = 1
    # Counted again only once the period has passed: till then read is the last count's.
    outputs.refresh('wheel_body', clock[0] + PERIOD_NS - 1)
    assert outputs.read == frozenset()
    outputs.refresh('wheel_body', clock[0] + PERIOD_NS)
    assert outputs.read == frozenset(by_topic['wheel_pose'].quantities
                                     + by_topic['camber'].quantities)
    assert len(outputs.read) == 3
    # Advertised again: nothing counts as read until the next refresh counts the readers.
    outputs.advertise(OUTPUTS[:1])
    assert outputs.read == frozenset()
    outputs.publish(1, 6, values())
    assert not any(handle.published for handle in node.handles.values())
