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

"""The README's tables agree with the code."""

import math
from pathlib import Path
import re
import subprocess
import sys

import pytest

from steer_tyre_kinematics import kinematics
from steer_tyre_kinematics.axle import solve_axle
from steer_tyre_kinematics.interface import AXLE_QUANTITIES
from steer_tyre_kinematics.interface import axle_quantity_values
from steer_tyre_kinematics.interface import OUTPUT_QOS_DEPTH
from steer_tyre_kinematics.interface import OUTPUTS
from steer_tyre_kinematics.parameters import AXLE_DEFAULTS, axle_from_parameters, AXLE_PARAMETERS
from steer_tyre_kinematics.parameters import DEFAULTS, geometry_from_parameters, PARAMETERS

README = (Path(__file__).resolve().parents[1] / 'README.md').read_text(encoding='utf-8')


def section(heading):
    """Return the README's text from the heading to the next heading of its level."""
    level = heading.split()[0]
    text = README.split(f'\n{heading}\n', 1)[1]
    return re.split(rf'^{level} ', text, maxsplit=1, flags=re.MULTILINE)[0]


def table_row(first_cell, text=README):
    rows = [line for line in text.splitlines() if line.startswith(f'| {first_cell} |')]
    assert len(rows) == 1, f'expected one README table row for {first_cell}'
    return [cell.strip() for cell in rows[0].strip('|').split('|')]


@pytest.mark.parametrize('spec', AXLE_PARAMETERS, ids=lambda spec: spec.name)
def test_axle_parameter_table(spec):
    _, unit, default, allowed = table_row(f'`{spec.name}`', section('## Steered axle'))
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
                      r'(\S+) \| (\d+) \| ([\d.]+) \| ([\d.]+) \|$', section('## Steered axle'),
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
    cells = table_row(f'`{spec.name}`', section('## Parameters'))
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
    assert table_row(f'`{output.topic}`') == [
        f'`{output.topic}`', output.msgtype, 'out', output.unit, output.meaning,
        f'reliable, volatile, depth {OUTPUT_QOS_DEPTH}']


def test_topic_table_lists_the_outputs_in_table_order():
    rows = [line.split('|')[1].strip() for line in README.splitlines()
            if line.endswith(f'| reliable, volatile, depth {OUTPUT_QOS_DEPTH} |')]
    assert rows == [f'`{output.topic}`' for output in OUTPUTS]


def test_eq21_table():
    geometry = geometry_from_parameters(DEFAULTS)
    rows = re.findall(r'^\| ([+-]\d+) \| (\S+) \| (\S+) \| (\S+) \|$', README, re.MULTILINE)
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
])
def test_measured_table_is_the_committed_report(script, report):
    root = Path(__file__).resolve().parents[1]
    completed = subprocess.run(
        [sys.executable, str(root / 'bench' / script), '--markdown-from',
         str(root / 'docs' / report)], capture_output=True, text=True, check=True)
    assert completed.stdout.strip() in README


def test_reliability_counts_are_the_tests_own():
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import test_node_attack
    rows = {row[0]: row for row in ([cell.strip() for cell in line.strip('|').split(' | ')]
                                    for line in README.splitlines()
                                    if line.startswith('| node, '))}
    assert rows['node, wire (`test/test_node_attack.py`)'][1].startswith(
        f'{test_node_attack.WIRE_CASES_PER_TOPIC} per input topic, '
        f'{3 * test_node_attack.WIRE_CASES_PER_TOPIC}')
    assert rows['node, parameters'][1].startswith(f'{test_node_attack.PARAMETER_REQUESTS} ')
    assert rows['node, params files at start-up'][1] == str(test_node_attack.PARAMS_FILE_CASES)
    assert rows['node, flood'][1].startswith(f'{test_node_attack.FLOOD_S:g} s ')
