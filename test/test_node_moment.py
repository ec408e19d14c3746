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

"""The node's kingpin moment: tyre_wrench accepted, expired, ignored; vertical_load set."""

import math
import time

import pytest
from ros_harness import NodeProcess
from ros_harness import RosClient
from steer_tyre_kinematics.interface import TYRE_WRENCH_TOPIC
from steer_tyre_kinematics.interface import TYRE_WRENCH_TYPE
from steer_tyre_kinematics.kinematics import kingpin_moment
from steer_tyre_kinematics.kinematics import solve_float
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import geometry_from_parameters
from steer_tyre_kinematics.parameters import SPECS
from test_node import ask_angle
from test_node import assert_outputs_match

NAMESPACE = '/moment'
GEOMETRY = geometry_from_parameters(DEFAULTS)
DELTA = 0.45
FORCE = (350.0, -1200.0, 3800.0)
TORQUE = (12.0, -7.0, 25.0)
TOLERANCE = 1e-9
"""N m: the node's float path against the array path here."""
APPLY_TIMEOUT_S = 10.0
# s: the node's tyre_wrench_timeout here, 4 times the default: a wrench must stay in force from
# its arrival to the answer that shows it, however slow this machine is (the expiry tests wait
# this long on the node clock).
WRENCH_TIMEOUT_S = 4 * SPECS['tyre_wrench_timeout'].default


@pytest.fixture(scope='module')
def moment_node():
    """Yield the node with the default parameters in /moment, and a client there."""
    with NodeProcess(namespace=NAMESPACE, parameters={'tyre_wrench_timeout': WRENCH_TIMEOUT_S}) \
            as process, RosClient(NAMESPACE) as client:
        client.wait_for_node(process)
        assert client.wait_for_wrench_subscriptions(APPLY_TIMEOUT_S)
        yield process, client


def static_moment(delta, load=DEFAULTS['vertical_load']):
    return kingpin_moment(GEOMETRY, delta, (0.0, 0.0, load))


def apply_wrench(client, force, torque, frame_id=''):
    """
    Publish the wrench until the node uses it; return the first answer that does.

    A publisher matched on our side may not yet be matched on the node's, and what is published
    before that is lost, so the wrench is sent again until an answer shows it.
    """
    expected = kingpin_moment(GEOMETRY, DELTA, force, torque)
    deadline = time.monotonic() + APPLY_TIMEOUT_S
    while time.monotonic() < deadline:
        client.publish_wrench(force, torque, frame_id)
        client.spin_for(0.05)
        outputs = ask_angle(client, DELTA)
        if outputs.kingpin_moment.data == pytest.approx(expected, abs=TOLERANCE):
            return outputs
    raise AssertionError(f'the node did not apply the wrench within {APPLY_TIMEOUT_S} s')


def test_tyre_wrench_topic_is_subscribed(moment_node):
    _, client = moment_node
    subscribed = dict(client.node.get_subscriber_names_and_types_by_node(
        'steer_tyre_kinematics', NAMESPACE))
    assert subscribed[f'{NAMESPACE}/{TYRE_WRENCH_TOPIC}'] == [TYRE_WRENCH_TYPE]


def test_static_vertical_load_by_default(moment_node):
    process, client = moment_node
    client.spin_for(WRENCH_TIMEOUT_S + 0.2)  # earlier tests' wrenches
    for delta in (-0.6, 0.0, 0.52):
        outputs = ask_angle(client, delta)
        assert_outputs_match(outputs, GEOMETRY, delta, DEFAULTS['frame_id'])
        assert outputs.kingpin_moment.data == pytest.approx(static_moment(delta), abs=TOLERANCE)
        assert outputs.jacking_height.data == pytest.approx(
            solve_float(GEOMETRY, delta).jacking_height, abs=1e-12)


@pytest.mark.parametrize('frame_id', ['', DEFAULTS['frame_id']])
def test_a_wrench_applies_to_the_following_inputs(moment_node, frame_id):
    _, client = moment_node
    outputs = apply_wrench(client, FORCE, TORQUE, frame_id)
    assert_outputs_match(outputs, GEOMETRY, DELTA, DEFAULTS['frame_id'], FORCE, TORQUE)
    for delta in (-0.3, 0.7):
        assert ask_angle(client, delta).kingpin_moment.data == pytest.approx(
            kingpin_moment(GEOMETRY, delta, FORCE, TORQUE), abs=TOLERANCE)


def test_a_wrench_expires_after_the_timeout(moment_node):
    _, client = moment_node
    apply_wrench(client, FORCE, TORQUE)
    client.spin_for(WRENCH_TIMEOUT_S + 0.3)
    assert ask_angle(client, DELTA).kingpin_moment.data == pytest.approx(
        static_moment(DELTA), abs=TOLERANCE)


def test_a_zero_timeout_never_expires(moment_node):
    _, client = moment_node
    assert all(result.successful for result in client.set_parameters(
        {'tyre_wrench_timeout': 0.0}))
    try:
        apply_wrench(client, FORCE, TORQUE)
        client.spin_for(WRENCH_TIMEOUT_S + 0.5)
        assert ask_angle(client, DELTA).kingpin_moment.data == pytest.approx(
            kingpin_moment(GEOMETRY, DELTA, FORCE, TORQUE), abs=TOLERANCE)
    finally:
        client.set_parameters({'tyre_wrench_timeout': WRENCH_TIMEOUT_S})


@pytest.mark.parametrize(('frame_id', 'force', 'warning'), [
    ('left_hub', FORCE, "in frame 'left_hub': it must be in frame_id 'wheel_body'"),
    ('', (math.nan, 0.0, 4000.0), 'with a non-finite component'),
    ('', (0.0, math.inf, 4000.0), 'with a non-finite component'),
])
def test_an_invalid_wrench_is_ignored_with_a_warning(moment_node, frame_id, force, warning):
    process, client = moment_node
    # The valid wrench must not expire while the warning, throttled, comes.
    assert client.set_parameters({'tyre_wrench_timeout': 0.0})[0].successful
    try:
        apply_wrench(client, FORCE, TORQUE)
        # Sent until a new warning line shows the node took it (an earlier one may throttle it).
        warnings = process.stderr().count(warning)
        deadline = time.monotonic() + APPLY_TIMEOUT_S
        while process.stderr().count(warning) == warnings:
            assert time.monotonic() < deadline, f'no warning {warning!r}'
            client.publish_wrench(force, TORQUE, frame_id)
            client.spin_for(0.25)
        # The valid wrench before it stays in force.
        assert ask_angle(client, DELTA).kingpin_moment.data == pytest.approx(
            kingpin_moment(GEOMETRY, DELTA, FORCE, TORQUE), abs=TOLERANCE)
    finally:
        client.set_parameters({'tyre_wrench_timeout': WRENCH_TIMEOUT_S})
    assert process.returncode is None


def test_vertical_load_is_runtime_changeable(moment_node):
    _, client = moment_node
    client.spin_for(WRENCH_TIMEOUT_S + 0.2)
    try:
        assert all(result.successful for result in client.set_parameters(
            {'vertical_load': 6500.0}))
        assert ask_angle(client, DELTA).kingpin_moment.data == pytest.approx(
            static_moment(DELTA, 6500.0), abs=TOLERANCE)
    finally:
        client.set_parameters({'vertical_load': DEFAULTS['vertical_load']})


@pytest.mark.parametrize(('name', 'value'), [
    ('vertical_load', -1.0), ('vertical_load', 200001.0), ('vertical_load', math.nan),
    ('vertical_load', 'heavy'), ('tyre_wrench_timeout', -0.1), ('tyre_wrench_timeout', math.inf),
])
def test_invalid_load_parameters_are_rejected_and_change_nothing(moment_node, name, value):
    _, client = moment_node
    (result,) = client.set_parameters({name: value})
    assert not result.successful
    spec = SPECS[name]
    assert name in result.reason
    assert str(spec.minimum) in result.reason and str(spec.maximum) in result.reason
    # This node's values: the defaults but tyre_wrench_timeout.
    values = dict(DEFAULTS, tyre_wrench_timeout=WRENCH_TIMEOUT_S)
    assert client.get_parameters([name]) == {name: values[name]}
    client.spin_for(WRENCH_TIMEOUT_S + 0.2)
    assert ask_angle(client, DELTA).kingpin_moment.data == pytest.approx(
        static_moment(DELTA), abs=TOLERANCE)
