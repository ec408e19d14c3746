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

"""The table of outputs: consistent in itself and with the state that fills it."""

import math

import numpy as np
import pytest
from steer_tyre_kinematics.axle_node import ANGLE_INPUTS
from steer_tyre_kinematics.bag.cdr import ENCODERS
from steer_tyre_kinematics.interface import ACKERMANN_TYPE
from steer_tyre_kinematics.interface import AXLE_INPUT_TOPICS
from steer_tyre_kinematics.interface import AXLE_OUTPUTS
from steer_tyre_kinematics.interface import output_numbers
from steer_tyre_kinematics.interface import OUTPUT_TOPICS
from steer_tyre_kinematics.interface import OUTPUTS
from steer_tyre_kinematics.interface import published_axle_outputs
from steer_tyre_kinematics.interface import QUANTITIES
from steer_tyre_kinematics.interface import quantity_values
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.messages import MESSAGE_TYPES
from steer_tyre_kinematics.parameters import AXLE_INPUT_CHOICES
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import geometry_from_parameters
from steer_tyre_kinematics.sweep import CSV_COLUMNS

GEOMETRY = geometry_from_parameters(DEFAULTS)
FORCE = (0.0, 0.0, DEFAULTS['vertical_load'])


def test_topics_and_csv_columns_are_unique():
    assert len(OUTPUT_TOPICS) == len(OUTPUTS)
    assert len(set(CSV_COLUMNS)) == len(CSV_COLUMNS)


@pytest.mark.parametrize('output', OUTPUTS, ids=lambda output: output.topic)
def test_every_output_has_its_quantities_a_message_type_and_an_encoder(output):
    assert output.quantities and set(output.quantities) <= set(QUANTITIES)
    assert output.msgtype in MESSAGE_TYPES and output.msgtype in ENCODERS
    assert output.unit and output.meaning


@pytest.mark.parametrize('output', OUTPUTS, ids=lambda output: output.topic)
def test_columns_count_the_numbers_of_the_quantities(output):
    values = quantity_values(GEOMETRY, solve(GEOMETRY, 0.3), FORCE)
    assert output_numbers(output, values).shape == (len(output.columns),)
    deltas = np.linspace(-1.0, 1.0, 7).reshape(7, 1)
    array_values = quantity_values(GEOMETRY, solve(GEOMETRY, deltas), FORCE)
    numbers = output_numbers(output, array_values, deltas.shape)
    assert numbers.shape == (7, 1, len(output.columns))
    one = quantity_values(GEOMETRY, solve(GEOMETRY, float(deltas[2, 0])), FORCE)
    np.testing.assert_allclose(numbers[2, 0], output_numbers(output, one), rtol=1e-14, atol=1e-15)


@pytest.mark.parametrize('output', OUTPUTS, ids=lambda output: output.topic)
def test_a_filled_message_reads_back_the_numbers(output):
    values = quantity_values(GEOMETRY, solve(GEOMETRY, -0.45), FORCE, (1.0, 2.0, 3.0))
    kind = MESSAGE_TYPES[output.msgtype]
    message = kind.message_class()
    stamp = message.header.stamp.__class__(sec=3, nanosec=4) if hasattr(message, 'header') \
        else None
    indices = tuple(QUANTITIES.index(name) for name in output.quantities)
    kind.fill(message, stamp, 'frame', values, indices)
    np.testing.assert_array_equal(kind.read(message), output_numbers(output, values))
    if stamp is not None:
        assert message.header.frame_id == 'frame' and message.header.stamp == stamp


def test_readable_columns_convert_angles_to_degrees():
    for output in OUTPUTS:
        for column in output.columns:
            if column.csv.endswith('_rad'):
                assert column.scale == pytest.approx(180.0 / math.pi)


@pytest.mark.parametrize('theta_is_input', [True, False])
@pytest.mark.parametrize('linkage', ['rack', 'ackermann'])
def test_published_axle_outputs_drop_theta_as_input_and_a_missing_rack(theta_is_input, linkage):
    topics = [output.topic for output in published_axle_outputs(theta_is_input, linkage)]
    assert ('steering_wheel_angle' in topics) is not theta_is_input
    assert ('rack_force' in topics) is (linkage == 'rack')
    assert 'ackermann_percentage' not in topics
    assert topics == [output.topic for output in AXLE_OUTPUTS if output.topic in topics]
    assert len(topics) == len(AXLE_OUTPUTS) - 1 - theta_is_input - (linkage != 'rack')


def test_every_axle_input_has_its_topic_and_its_type_in_the_node():
    assert tuple(AXLE_INPUT_TOPICS) == AXLE_INPUT_CHOICES
    assert len(set(AXLE_INPUT_TOPICS.values())) == len(AXLE_INPUT_CHOICES)
    assert {choice: (topic, angle_input.type_name)
            for choice, (topic, angle_input) in ANGLE_INPUTS.items()} == {
        choice: (topic, ACKERMANN_TYPE if choice == 'ackermann' else 'std_msgs/msg/Float64')
        for choice, topic in AXLE_INPUT_TOPICS.items()}
