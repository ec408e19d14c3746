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

"""The node with road-wheel angle input: psi in, everything for delta(psi) out."""

import math

import pytest
from ros_harness import NodeProcess
from ros_harness import RosClient
from steer_tyre_kinematics.kinematics import road_wheel_angle_reach
from steer_tyre_kinematics.kinematics import steering_angle_from_road_wheel_angle
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import geometry_from_parameters
from test_node import ask_angle
from test_node import assert_outputs_match

NAMESPACE = '/road_wheel'
JOINT = 'front_left_steer'
STEEP = {'caster_angle': math.radians(-60.0), 'lean_angle': math.radians(20.0)}


@pytest.fixture(scope='module')
def road_wheel_node():
    """Yield the node in /road_wheel reading psi on steering_angle, and a client there."""
    with NodeProcess(namespace=NAMESPACE, parameters={'input_angle': 'road_wheel'}) as process, \
            RosClient(NAMESPACE) as client:
        client.wait_for_node(process)
        yield process, client


@pytest.mark.parametrize('psi_deg', [-40.0, -5.0, 0.0, 12.5, 35.0, 179.0])
def test_psi_in_gives_the_outputs_of_its_delta(road_wheel_node, psi_deg):
    _, client = road_wheel_node
    geometry = geometry_from_parameters(DEFAULTS)
    psi = math.radians(psi_deg)
    outputs = ask_angle(client, psi)
    delta = steering_angle_from_road_wheel_angle(geometry, psi)
    assert_outputs_match(outputs, geometry, delta, DEFAULTS['frame_id'])
    assert outputs.road_wheel_angle.data == pytest.approx(psi, abs=1e-12)


def test_unreachable_psi_is_ignored_with_a_warning_giving_the_reach(road_wheel_node):
    process, client = road_wheel_node
    assert all(result.successful for result in client.set_parameters(STEEP))
    try:
        geometry = geometry_from_parameters(dict(DEFAULTS, **STEEP))
        low, high = road_wheel_angle_reach(geometry)
        client.publish_angle(high + 0.2)
        outputs = ask_angle(client, 0.5 * high)
        assert outputs.road_wheel_angle.data == pytest.approx(0.5 * high, abs=1e-12)
        assert client.pending() == dict.fromkeys(client.pending(), 0)
        assert process.wait_for_output(
            f'ignoring road-wheel angle {high + 0.2} rad: beyond the reach [{low:.6g}, '
            f'{high:.6g}] rad of the kingpin in force')
        assert process.returncode is None
    finally:
        client.set_parameters({name: DEFAULTS[name] for name in STEEP})


def test_input_angle_changes_at_run_time_and_rejects_other_kinds(road_wheel_node):
    _, client = road_wheel_node
    geometry = geometry_from_parameters(DEFAULTS)
    try:
        assert all(result.successful for result in client.set_parameters(
            {'input_angle': 'kingpin'}))
        assert_outputs_match(ask_angle(client, 0.4), geometry, 0.4, DEFAULTS['frame_id'])
        (result,) = client.set_parameters({'input_angle': 'ackermann'})
        assert not result.successful
        assert result.reason == ("input_angle must be one of 'kingpin', 'road_wheel', got "
                                 "'ackermann'")
        assert client.get_parameters(['input_angle']) == {'input_angle': 'kingpin'}
    finally:
        client.set_parameters({'input_angle': 'road_wheel'})
    outputs = ask_angle(client, 0.4)
    assert outputs.road_wheel_angle.data == pytest.approx(0.4, abs=1e-12)


def test_joint_position_is_psi_too():
    with NodeProcess(namespace='/road_wheel_joint', parameters={
            'input_angle': 'road_wheel', 'steering_joint': JOINT}) as process, \
            RosClient('/road_wheel_joint') as client:
        client.wait_for_node(process)
        client.publish_joint_state([JOINT], [0.3])
        (outputs,) = client.collect(1)
        geometry = geometry_from_parameters(DEFAULTS)
        assert_outputs_match(outputs, geometry,
                             steering_angle_from_road_wheel_angle(geometry, 0.3),
                             DEFAULTS['frame_id'])
        assert outputs.road_wheel_angle.data == pytest.approx(0.3, abs=1e-12)
