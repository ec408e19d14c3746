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

"""The tables of the README and the documentation pages agree with the code."""

import math
from pathlib import Path
import re
import subprocess
import sys

from documentation import DOCUMENTATION
from documentation import PAGES
from documentation import section
from documentation import table_row
import pytest
from steer_tyre_kinematics import kinematics
from steer_tyre_kinematics.axle import solve_axle
from steer_tyre_kinematics.interface import AXLE_OUTPUTS
from steer_tyre_kinematics.interface import AXLE_QUANTITIES
from steer_tyre_kinematics.interface import axle_quantity_values
from steer_tyre_kinematics.interface import INPUT_QOS_DEPTH
from steer_tyre_kinematics.interface import OUTPUT_QOS_DEPTH
from steer_tyre_kinematics.interface import OUTPUTS
from steer_tyre_kinematics.interface import ROBOT_DESCRIPTION_QOS_DEPTH
from steer_tyre_kinematics.interface import ROBOT_DESCRIPTION_TOPIC
from steer_tyre_kinematics.interface import ROBOT_DESCRIPTION_TYPE
from steer_tyre_kinematics.interface import TYRE_WRENCH_TOPIC
from steer_tyre_kinematics.parameters import AXLE_DEFAULTS, axle_from_parameters, AXLE_PARAMETERS
from steer_tyre_kinematics.parameters import AXLE_NODE_PARAMETERS
from steer_tyre_kinematics.parameters import DEFAULTS, geometry_from_parameters, PARAMETERS

WHEEL_TOPICS, AXLE_NODE = PAGES['topics'], PAGES['axle_node']


@pytest.mark.parametrize('spec', [spec for spec in AXLE_PARAMETERS
                                  if spec not in AXLE_NODE_PARAMETERS], ids=lambda spec: spec.name)
def test_axle_parameter_table(spec):
    _, unit, default, allowed = table_row(f'`{spec.name}`', section('Steered axle'))
    assert unit == (spec.unit or '—')
    if spec.length:
        assert default == '[' + ', '.join(map(repr, spec.default)) + ']'
    elif spec.choices:
        assert default == f'`{spec.default}`'
        assert allowed == ' or '.join(f'`{choice}`' for choice in spec.choices)
    else:
        assert default.split()[0] == repr(spec.default)
    if spec.minimum is not None:
        assert allowed.startswith(f'[{spec.minimum}, {spec.maximum}]')


def test_axle_example_table_is_the_default_car():
    axle = axle_from_parameters(AXLE_DEFAULTS)
    rows = re.findall(r'^\| (\d+) \| ([\d.]+), ([\d.]+) \| ([\d.]+) \| ([\d.]+) \| (\d+) % \| '
                      r'(\S+) \| (\d+) \| ([\d.]+) \| ([\d.]+) \|$', section('Steered axle'),
                      re.MULTILINE)
    assert len(rows) == 4
    for row in rows:
        theta = math.radians(float(row[0]))
        state = solve_axle(axle, theta)
        values = axle_quantity_values(axle, state, [((0.0, 0.0, 4000.0), None)] * 2)
        torque = values[AXLE_QUANTITIES.index('steering_wheel_torque')]
        rack = values[AXLE_QUANTITIES.index('rack_force')]
        assert row[1:] == (
            *(f'{math.degrees(delta):.3f}' for delta in state.steering_angles),
            f'{math.degrees(state.bicycle_angle):.3f}',
            f'{math.degrees(state.ackermann_error):.3f}',
            f'{state.ackermann_percentage:.0f}', f'{torque:.2f}'.replace('-', '−'), f'{rack:.0f}',
            f'{state.body_lift * 1e3:.2f}', f'{math.degrees(state.body_roll):.3f}')


@pytest.mark.parametrize('spec', PARAMETERS, ids=lambda spec: spec.name)
def test_parameter_table(spec):
    cells = table_row(f'`{spec.name}`', section('Parameters'))
    if spec.minimum is not None:
        assert cells[2] == spec.unit
        assert cells[3].split()[0] == repr(spec.default)
        assert cells[4] == f'[{spec.minimum}, {spec.maximum}]'
    elif spec.default:
        assert f'`{spec.default}`' in cells[3]
    else:
        assert cells[3] == 'empty'


@pytest.mark.parametrize('output', OUTPUTS, ids=lambda output: output.topic)
def test_topic_table(output):
    assert table_row(f'`{output.topic}`', WHEEL_TOPICS) == [
        f'`{output.topic}`', output.msgtype, 'out', output.unit, output.meaning,
        f'reliable, volatile, depth {OUTPUT_QOS_DEPTH}']


def test_topic_table_gives_the_inputs_depth():
    description = f'`{ROBOT_DESCRIPTION_TOPIC}`'
    inputs = {line.split('|')[1].strip(): line for line in WHEEL_TOPICS.splitlines()
              if line.startswith('| `') and line.split('|')[3].strip().startswith('in')}
    assert len(inputs) == 4
    for topic, line in inputs.items():
        if topic == description:
            # The URDF, latched as robot_state_publisher offers it.
            assert line.endswith(f'| reliable, transient local, depth '
                                 f'{ROBOT_DESCRIPTION_QOS_DEPTH} |')
            continue
        reliability = 'best effort' if topic == f'`{TYRE_WRENCH_TOPIC}`' else '`input_qos`'
        assert line.endswith(f'| {reliability}, depth {INPUT_QOS_DEPTH} |')
    assert table_row(description, WHEEL_TOPICS)[1:3] == [
        ROBOT_DESCRIPTION_TYPE, 'in, when `urdf_steering_joint` is set and the parameter '
        '`robot_description` is empty']


def test_topic_table_lists_the_outputs_in_table_order():
    for text, outputs in ((WHEEL_TOPICS, OUTPUTS),
                          (AXLE_NODE, [row for row in AXLE_OUTPUTS if row.published])):
        rows = [line.split('|')[1].strip() for line in text.splitlines()
                if line.endswith(f'| reliable, volatile, depth {OUTPUT_QOS_DEPTH} |')]
        assert rows == [f'`{output.topic}`' for output in outputs]


def axle_topic_row(output):
    """Return the axle node section's topic table row of an AXLE_OUTPUTS row, as cells."""
    direction = {'steering_wheel_angle': 'out, unless it is the input',
                 'rack_force': 'out, rack linkage only'}.get(output.topic, 'out')
    return [f'`{output.topic}`', output.msgtype, direction, output.unit, output.meaning,
            f'reliable, volatile, depth {OUTPUT_QOS_DEPTH}']


def axle_parameter_row(spec):
    """Return the axle node section's parameter table row of a spec, as cells."""
    default = (f'`{spec.default}`' if spec.default else 'empty') if isinstance(
        spec.default, str) else repr(spec.default)
    allowed = f'[{spec.minimum}, {spec.maximum}]' if spec.minimum is not None else (
        ', '.join(f'`{choice}`' for choice in spec.choices) or 'a string')
    return [f'`{spec.name}`', spec.unit or '—', default, allowed, spec.meaning]


def markdown_row(cells):
    """Return a markdown table row of cells, a | in a cell escaped."""
    return '| ' + ' | '.join(cell.replace('|', '\\|') for cell in cells) + ' |'


@pytest.mark.parametrize('output', [row for row in AXLE_OUTPUTS if row.published],
                         ids=lambda output: output.topic)
def test_axle_node_topic_table(output):
    assert table_row(f'`{output.topic}`', AXLE_NODE) == axle_topic_row(output)


@pytest.mark.parametrize('spec', AXLE_NODE_PARAMETERS, ids=lambda spec: spec.name)
def test_axle_node_parameter_table(spec):
    assert table_row(f'`{spec.name}`', AXLE_NODE) == axle_parameter_row(spec)


def test_eq21_table():
    geometry = geometry_from_parameters(DEFAULTS)
    rows = re.findall(r'^\| ([+-]\d+) \| (\S+) \| (\S+) \| (\S+) \|$', PAGES['eq21'],
                      re.MULTILINE)
    assert len(rows) >= 4
    for delta_deg, camber_deg, drift_deg, eq21_deg in rows:
        delta = math.radians(float(delta_deg))
        state = kinematics.solve(geometry, delta)
        cos_eq21 = kinematics.paper_cos_contact_drift_eq21(
            geometry.caster_angle, geometry.lean_angle, delta)
        assert camber_deg == f'{math.degrees(state.camber):+.3f}'
        assert drift_deg == f'{math.degrees(state.contact_drift):+.3f}'
        assert eq21_deg == f'{math.degrees(math.acos(min(cos_eq21, 1.0))):.3f}'


@pytest.mark.parametrize(('script', 'report'), [
    ('run.py', 'benchmark.json'),  # the Performance table
    ('soak.py', 'soak.json'),
    ('stops.py', 'stops.json'),
    ('run.py', 'axle_benchmark.json'),  # the steered axle node's paragraph
])
def test_measured_table_is_the_committed_report(script, report):
    root = Path(__file__).resolve().parents[1]
    completed = subprocess.run(
        [sys.executable, str(root / 'bench' / script), '--markdown-from',
         str(root / 'bench' / 'records' / report)], capture_output=True, text=True, check=True)
    assert completed.stdout.strip() in DOCUMENTATION


def test_reliability_counts_are_the_tests_own():
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import test_node_attack
    rows = {row[0]: row for row in ([cell.strip() for cell in line.strip('|').split(' | ')]
                                    for line in PAGES['reliability'].splitlines()
                                    if line.startswith('| node, '))}
    assert rows['node, wire (`test/test_node_attack.py`)'][1].startswith(
        f'{test_node_attack.WIRE_CASES_PER_TOPIC} per input topic, '
        f'{3 * test_node_attack.WIRE_CASES_PER_TOPIC}')
    assert rows['node, parameters'][1].startswith(f'{test_node_attack.PARAMETER_REQUESTS} ')
    assert rows['node, params files at start-up'][1] == str(test_node_attack.PARAMS_FILE_CASES)
    assert rows['node, flood'][1].startswith(f'{test_node_attack.FLOOD_S:g} s ')
