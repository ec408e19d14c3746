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

"""colcon builds the package and installs it where ros2 run and ros2 launch look for it."""

import os
from pathlib import Path
import re
import subprocess
import sys

import numpy as np
import pytest
from ros_harness import AXLE
from ros_harness import NodeProcess
from ros_harness import RosClient

from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.parameters import AXLE_DEFAULTS
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import geometry_from_parameters
from test_axle_node import assert_axle_outputs_match

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = 'steer_tyre_kinematics'
# The variable that makes Fast DDS 2.14 load a profile (bench_node.PROFILES_FILE_VARIABLE).
PROFILES_FILE_VARIABLE = 'FASTRTPS_DEFAULT_PROFILES_FILE'
EXECUTABLES = ('steer_tyre_node', 'steer_axle_node', 'steer_tyre_bag', 'steer_tyre_sweep',
               'steer_tyre_demo', 'steer_tyre_urdf')


@pytest.fixture(scope='module')
def install(tmp_path_factory):
    """Return (install base, environment of a shell that sourced its setup.bash)."""
    work = tmp_path_factory.mktemp('colcon')
    build = subprocess.run(
        [sys.executable, '-m', 'colcon', '--log-base', str(work / 'log'), 'build',
         '--paths', str(ROOT), '--build-base', str(work / 'build'),
         '--install-base', str(work / 'install')],
        cwd=work, capture_output=True, text=True, timeout=300)
    assert build.returncode == 0, build.stdout + build.stderr
    sourced = subprocess.run(
        ['bash', '-c', f'source {work / "install" / "setup.bash"} && env -0'],
        capture_output=True, text=True, check=True, timeout=60)
    environment = dict(line.split('=', 1) for line in sourced.stdout.split('\0') if '=' in line)
    return work / 'install', environment


def test_executables_and_config_are_installed(install):
    base, _ = install
    prefix = base / PACKAGE
    for executable in EXECUTABLES:
        path = prefix / 'lib' / PACKAGE / executable
        assert path.is_file() and os.access(path, os.X_OK), path
    for config in sorted((ROOT / 'config').iterdir()):
        installed = prefix / 'share' / PACKAGE / 'config' / config.name
        assert installed.read_bytes() == config.read_bytes()
    assert (prefix / 'share' / PACKAGE / 'package.xml').is_file()
    assert (prefix / 'share' / 'ament_index' / 'resource_index' / 'packages' / PACKAGE).is_file()


def test_ament_index_resolves_the_executables_as_ros2_run_does(install):
    base, environment = install
    # ros2run: get_package_prefix(), then the executable files in <prefix>/lib/<package>.
    script = (
        'import os, sys\n'
        'from ament_index_python.packages import get_package_prefix\n'
        'from ament_index_python.packages import get_package_share_directory\n'
        f'prefix = get_package_prefix({PACKAGE!r})\n'
        f'lib = os.path.join(prefix, "lib", {PACKAGE!r})\n'
        'print(prefix)\n'
        'print(get_package_share_directory(%r))\n'
        'print(" ".join(sorted(name for name in os.listdir(lib)\n'
        '                      if os.access(os.path.join(lib, name), os.X_OK))))\n'
        'import steer_tyre_kinematics\n'
        'print(steer_tyre_kinematics.__file__)\n' % PACKAGE)
    result = subprocess.run([sys.executable, '-c', script], env=environment, cwd=base,
                            capture_output=True, text=True, check=True, timeout=60)
    prefix, share, executables, module = result.stdout.split('\n')[:4]
    assert Path(prefix) == base / PACKAGE
    assert Path(share) == base / PACKAGE / 'share' / PACKAGE
    assert executables.split() == sorted(EXECUTABLES)
    assert Path(module).is_relative_to(base / PACKAGE)


def test_installed_node_with_installed_front_left_yaml_publishes_correct_outputs(install):
    base, environment = install
    prefix = base / PACKAGE
    params_file = prefix / 'share' / PACKAGE / 'config' / 'front_left.yaml'
    geometry = geometry_from_parameters(DEFAULTS)
    with NodeProcess(executable=str(prefix / 'lib' / PACKAGE / 'steer_tyre_node'),
                     ros_args=('--params-file', str(params_file)), env=environment) as process, \
            RosClient() as client:
        client.wait_for_node(process)
        deltas = np.radians([-40.0, -12.5, 0.0, 7.0, 40.0])
        for delta in deltas:
            client.publish_angle(delta)
        for delta, outputs in zip(deltas, client.collect(len(deltas))):
            state = solve(geometry, float(delta))
            position = outputs.wheel_pose.pose.position
            point = outputs.contact_point.point
            assert outputs.wheel_pose.header.frame_id == DEFAULTS['frame_id']
            assert [position.x, position.y, position.z] == state.wheel_center.tolist()
            assert outputs.camber.data == state.camber
            assert outputs.contact_drift.data == state.contact_drift
            assert [point.x, point.y, point.z] == state.contact_point.tolist()
        assert process.stop() == 0


def test_installed_axle_node_with_the_installed_fast_dds_profile_publishes_correct_outputs(
        install):
    base, environment = install
    prefix = base / PACKAGE
    profile = prefix / 'share' / PACKAGE / 'config' / 'fastdds.xml'
    with NodeProcess(executable=str(prefix / 'lib' / PACKAGE / 'steer_axle_node'),
                     env={**environment, PROFILES_FILE_VARIABLE: str(profile)},
                     subject=AXLE) as process, RosClient(subject=AXLE) as client:
        client.wait_for_node(process)
        thetas = [-7.5, -0.25, 0.0, 1.0, 9.0]
        for theta in thetas:
            client.publish_input(AXLE_DEFAULTS, theta)
        for theta, outputs in zip(thetas, client.collect(len(thetas))):
            assert_axle_outputs_match(outputs, AXLE_DEFAULTS, theta)
        assert process.stop() == 0
        # Fast DDS reports a profile it cannot parse, or cannot find, and goes on without it.
        assert 'XMLPARSER' not in process.stdout() + process.stderr()


def test_fast_dds_reports_a_profile_it_cannot_parse(tmp_path):
    # What the test above looks for: an element Fast DDS does not know in the profile.
    broken = tmp_path / 'fastdds.xml'
    broken.write_text((ROOT / 'config' / 'fastdds.xml').read_text().replace(
        'nackSupressionDuration', 'nackSuppressionDuration'))
    probe = ('import rclpy\n'
             'from std_msgs.msg import Float64\n'
             'rclpy.init()\n'
             'rclpy.create_node("probe").create_publisher(Float64, "probe", 1)\n'
             'rclpy.shutdown()\n')
    result = subprocess.run([sys.executable, '-c', probe], capture_output=True, text=True,
                            env={**os.environ, PROFILES_FILE_VARIABLE: str(broken)},
                            timeout=60)
    assert result.returncode == 0
    # Without the colours of Fast DDS' log lines:
    printed = re.sub('\x1b\\[[0-9;]*m', '', result.stdout + result.stderr)
    assert "[XMLPARSER Error] Invalid element found into 'writerTimesType'" in printed
