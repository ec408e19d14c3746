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
config/ comes from the parameter table; the params-file loader reads its files as ros2 does.

config/*.yaml are the tables' defaults; config/*.urdf and *.xacro what steer_tyre_urdf export
makes of them; python -m steer_tyre_kinematics.parameters config writes them all.
"""

import array
import math
from pathlib import Path

import pytest

from steer_tyre_kinematics import parameters
from steer_tyre_kinematics import urdf_command
from steer_tyre_kinematics.parameters import (
    DEFAULTS, load_parameters_file, mirrored, ParameterError)
from steer_tyre_kinematics.urdf import CONFIG_DESCRIPTIONS
from steer_tyre_kinematics.urdf import config_descriptions
from test_sweep import run_tool

CONFIG = Path(__file__).resolve().parents[1] / 'config'


def test_front_left_holds_exactly_the_defaults():
    assert load_parameters_file(CONFIG / 'front_left.yaml') == DEFAULTS


def test_front_right_is_the_mirror_image():
    right = load_parameters_file(CONFIG / 'front_right.yaml')
    assert right == mirrored(DEFAULTS)
    assert right['lean_angle'] == -DEFAULTS['lean_angle'] != 0.0
    assert right['kingpin_offset_y'] == -DEFAULTS['kingpin_offset_y'] != 0.0
    assert right['caster_angle'] == DEFAULTS['caster_angle']


def test_axle_holds_exactly_the_axle_tables_defaults():
    values = load_parameters_file(CONFIG / 'axle.yaml', table=parameters.AXLE_TABLE)
    assert values == parameters.AXLE_DEFAULTS
    assert values['frame_id'] == 'front_axle' and values['input'] == 'steering_wheel'


def test_double_arrays_as_rclpy_passes_them():
    # rclpy 7.1.6 passes a double array as a list when the node sets it, as an
    # array.array('d') when it comes from a parameter service or message.
    spec = parameters.AXLE_SPECS['left.tie_rod_inner']
    for value in ([-0.1, 0.4, -0.05], array.array('d', [-0.1, 0.4, -0.05])):
        assert spec.reason_to_reject(value) is None
    for value in (array.array('d', [0.1, 0.2]), array.array('d', [0.0, 9.0, 0.0]),
                  array.array('l', [0, 1, 0]), (0.1, 'a', 0.2), '0.1 0.2 0.3'):
        assert spec.name in spec.reason_to_reject(value)


@pytest.mark.parametrize('file_name', sorted(parameters.CONFIG_FILES))
def test_config_files_are_as_written_by_the_parameter_table(file_name):
    comment, values, table = parameters.CONFIG_FILES[file_name]
    assert (CONFIG / file_name).read_text(encoding='utf-8') == \
        parameters.render_parameters_yaml(values, comment, table)


@pytest.mark.parametrize('file_name', sorted(CONFIG_DESCRIPTIONS))
def test_config_urdf_and_xacro_are_as_the_export_writes_them(file_name):
    assert (CONFIG / file_name).read_text(encoding='utf-8') == \
        dict(config_descriptions())[file_name]


def _without_comments(text):
    return [line for line in text.splitlines() if not line.startswith('<!--')]


@pytest.mark.parametrize('file_name', sorted(CONFIG_DESCRIPTIONS))
def test_config_urdf_and_xacro_are_what_the_tool_makes_of_configs_yaml(capsys, tmp_path,
                                                                       file_name):
    output = tmp_path / file_name
    params_file = CONFIG / CONFIG_DESCRIPTIONS[file_name][1]
    flags = ['--xacro'] if file_name.endswith('.xacro') else []
    status, _, err = run_tool(urdf_command.main, capsys, 'export', params_file, *flags,
                              '-o', output)
    assert (status, err) == (0, '')
    assert _without_comments(output.read_text(encoding='utf-8')) == \
        _without_comments((CONFIG / file_name).read_text(encoding='utf-8'))


def test_one_command_writes_all_of_config(tmp_path):
    assert parameters.main([str(tmp_path)]) == 0
    written = sorted(path.name for path in tmp_path.iterdir())
    assert written == sorted(set(parameters.CONFIG_FILES) | set(CONFIG_DESCRIPTIONS))
    for name in written:
        assert (tmp_path / name).read_bytes() == (CONFIG / name).read_bytes(), name


def test_a_plain_name_after_a_nested_group_reads_back(tmp_path):
    """Nested groups between plain names: each group line once, no empty one ('    :')."""
    specs = parameters.AXLE_PARAMETERS
    left, right = ([spec for spec in specs if spec.name.startswith(f'{side}.')]
                   for side in ('left', 'right'))
    plain = [spec for spec in specs if '.' not in spec.name]
    half = len(plain) // 2
    table = parameters.ParameterTable(parameters.AXLE_NODE_NAME,
                                      tuple(left + plain[:half] + right + plain[half:]),
                                      parameters.axle_from_parameters)
    text = parameters.render_parameters_yaml(table.defaults, 'interleaved', table)
    lines = text.splitlines()
    assert '    :' not in lines
    assert lines.count('    left:') == lines.count('    right:') == 1
    values = load_parameters_file(write(tmp_path, text), table=table)
    assert values == table.defaults == parameters.AXLE_DEFAULTS


def test_defaults_are_the_papers_example_for_a_front_left_wheel():
    assert math.degrees(DEFAULTS['caster_angle']) == pytest.approx(-5.0)
    assert math.degrees(DEFAULTS['lean_angle']) == pytest.approx(13.0)
    assert parameters.geometry_from_parameters(DEFAULTS).kingpin_axis[1] < 0.0


def write(tmp_path, text):
    path = tmp_path / 'params.yaml'
    path.write_text(text, encoding='utf-8')
    return path


@pytest.mark.parametrize('key, namespace', [
    ('steer_tyre_kinematics', '/'), ('/steer_tyre_kinematics', '/'), ('/**', '/'),
    ('/**', '/front_left'), ('/front_left/steer_tyre_kinematics', '/front_left'),
    ('front_left/steer_tyre_kinematics', 'front_left'), ('/**/steer_tyre_kinematics', '/a/b'),
    ('/front_left/*', '/front_left')])
def test_node_keys_select_the_node(tmp_path, key, namespace):
    path = write(tmp_path, f'{key}:\n  ros__parameters:\n    wheel_radius: 0.35\n')
    assert load_parameters_file(path, namespace=namespace)['wheel_radius'] == 0.35


@pytest.mark.parametrize('key, namespace', [
    ('other_node', '/'), ('steer_tyre_kinematics', '/front_left'),
    ('/rear_left/steer_tyre_kinematics', '/front_left'), ('/*', '/front_left')])
def test_other_keys_are_ignored(tmp_path, key, namespace):
    path = write(tmp_path, f'{key}:\n  ros__parameters:\n    wheel_radius: 0.35\n')
    assert load_parameters_file(path, namespace=namespace) == DEFAULTS


def test_later_entries_win_and_unknown_parameters_are_ignored(tmp_path):
    path = write(tmp_path, '/**:\n  ros__parameters:\n    wheel_radius: 0.35\n'
                           '    use_sim_time: true\n'
                           'steer_tyre_kinematics:\n  ros__parameters:\n    wheel_radius: 0.4\n')
    values = load_parameters_file(path)
    assert values == dict(DEFAULTS, wheel_radius=0.4)


@pytest.mark.parametrize('text, words', [
    ('/**:\n  ros__parameters:\n    wheel_radius: 7.0\n', ['wheel_radius', '[0.01, 5.0] m']),
    ('/**:\n  ros__parameters:\n    wheel_radius: 1\n', ['wheel_radius', 'int']),
    ('/**:\n  ros__parameters:\n    lean_angle: .nan\n', ['lean_angle', '[-1.5, 1.5] rad']),
    ('/**:\n  ros__parameters:\n    input_qos: fast\n', ['input_qos', "'best_effort'"]),
    ('/**:\n  ros__parameters:\n    frame_id: 3\n', ['frame_id', 'string']),
    ('/**:\n  wheel_radius: 0.3\n', ['ros__parameters']),
    ('- just a list\n', ['must map node names']),
    ('/**: [unclosed\n', ['not valid YAML']),
])
def test_bad_files_give_one_line_naming_the_problem(tmp_path, text, words):
    with pytest.raises(ParameterError) as error:
        load_parameters_file(write(tmp_path, text))
    message = str(error.value)
    assert '\n' not in message
    for word in words:
        assert word in message


def test_missing_file(tmp_path):
    with pytest.raises(ParameterError, match='cannot read params file'):
        load_parameters_file(tmp_path / 'absent.yaml')


def test_geometry_from_parameters_checks_ranges():
    geometry = parameters.geometry_from_parameters({'wheel_radius': 0.5})
    assert geometry.wheel_radius == 0.5
    assert geometry.caster_angle == DEFAULTS['caster_angle']
    with pytest.raises(ParameterError, match=r'caster_angle must be a double in \[-1.5, 1.5\]'):
        parameters.geometry_from_parameters({'caster_angle': 2.0})


def test_static_camber_and_toe_are_mirrored_and_reach_the_geometries():
    """The right wheel has both negated; 0 stays 0.0, not -0.0, in the files and defaults."""
    mounted = {'static_camber': -0.02, 'static_toe': 0.004}
    image = mirrored(mounted)
    assert image == {'static_camber': 0.02, 'static_toe': -0.004}
    assert math.copysign(1.0, mirrored(DEFAULTS)['static_toe']) == 1.0
    assert 'static_toe: 0.0\n' in (CONFIG / 'front_right.yaml').read_text()
    geometry = parameters.geometry_from_parameters(mounted)
    assert (geometry.static_camber, geometry.static_toe) == (-0.02, 0.004)
    axle = parameters.axle_from_parameters({f'left.{name}': value
                                            for name, value in mounted.items()}
                                           | {f'right.{name}': value
                                              for name, value in image.items()})
    assert (axle.left.kingpin.static_camber, axle.right.kingpin.static_toe) == (-0.02, -0.004)
    assert axle.left.origin == (0.0, 0.8, 0.0) and axle.right.origin == (0.0, -0.8, 0.0)
    assert parameters.AXLE_DEFAULTS['right.static_camber'] == 0.0
    with pytest.raises(ParameterError, match=r'left\.static_toe must be a double in '
                                             r'\[-0.5, 0.5\] rad'):
        parameters.axle_from_parameters({'left.static_toe': 0.6})
