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
tf2_msgs and ackermann_msgs as interfaces/build.sh builds them (or a ROS installation has them).

Their type hashes are the ones real ROS 2 Jazzy nodes carry, so the node's /tf and an
AckermannDriveStamped input interoperate with them; the build is skipped where they import and
fails in one line without its tools; colcon never crawls the packages.
"""

import os
from pathlib import Path
import shutil
import subprocess
import sys

from ackermann_msgs.msg import AckermannDrive
from ackermann_msgs.msg import AckermannDriveStamped
import pytest
import rclpy
from rclpy.context import Context
from tf2_msgs.msg import TFMessage

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / 'interfaces' / 'build.sh'
# The golden hashes of ROS 2 Jazzy's tf2_msgs and of ackermann_msgs' ros2 branch.
TYPE_HASHES = {
    'tf2_msgs/msg/TFMessage':
        'RIHS01_e369d0f05a23ae52508854b66f6aa0437f3449d652e8cbf22d5abe85d020f087',
    'ackermann_msgs/msg/AckermannDriveStamped':
        'RIHS01_48ca7612a08d3bb72744fd98b71b7cf2ea24c6ad50fa4e1aa0bbad963c90d8cf',
    'ackermann_msgs/msg/AckermannDrive':
        'RIHS01_acf287a224a947dd1b0b87d6d76cdb73f497b0237b8fc73be2173b2ebbb82c99',
}
CLASSES = {'tf2_msgs/msg/TFMessage': TFMessage,
           'ackermann_msgs/msg/AckermannDriveStamped': AckermannDriveStamped,
           'ackermann_msgs/msg/AckermannDrive': AckermannDrive}


def test_type_hashes_on_the_graph_are_the_golden_ones():
    """The hash a publisher announces, as a real Jazzy subscriber compares it."""
    context = Context()
    rclpy.init(context=context)
    try:
        node = rclpy.create_node('type_hash_probe', context=context)
        announced = {}
        for index, (msgtype, message_class) in enumerate(CLASSES.items()):
            node.create_publisher(message_class, f'type_hash_probe_{index}', 1)
            (info,) = node.get_publishers_info_by_topic(f'/type_hash_probe_{index}')
            announced[info.topic_type] = str(info.topic_type_hash)
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)
    assert announced == TYPE_HASHES


def fake_venv(tmp_path, python):
    """Return a directory whose bin/python runs python (a path), as build.sh's VENV."""
    venv = tmp_path / 'venv'
    (venv / 'bin').mkdir(parents=True)
    wrapper = venv / 'bin' / 'python'
    wrapper.write_text(f'#!/bin/sh\nexec {python} "$@"\n')
    wrapper.chmod(0o755)
    return venv


def path_of(tmp_path, tools):
    """Return a PATH of one directory holding only these tools (and sh, bash, dirname)."""
    tools_dir = tmp_path / 'tools'
    tools_dir.mkdir()
    for tool in ('sh', 'bash', 'dirname', *tools):
        (tools_dir / tool).symlink_to(shutil.which(tool))
    return str(tools_dir)


def run_build(venv, path):
    return subprocess.run(['bash', str(BUILD), str(venv)], capture_output=True, text=True,
                          env=dict(os.environ, PATH=path), timeout=60)


def test_build_is_skipped_where_the_packages_import(tmp_path):
    venv = fake_venv(tmp_path, sys.executable)
    result = run_build(venv, path_of(tmp_path, ()))   # no cmake, no compiler: none needed
    assert (result.returncode, result.stdout, result.stderr) == (0, '', '')
    assert sorted(os.listdir(venv)) == ['bin']


@pytest.mark.parametrize('tools, missing', [((), 'cmake'), (('cmake',), 'cc'),
                                            (('cmake', 'cc'), 'c++')])
def test_build_without_its_tools_fails_in_one_line(tmp_path, tools, missing):
    # A Python without the packages (-S: not even the venv's site-packages).
    venv = fake_venv(tmp_path, f'{sys.executable} -S')
    result = run_build(venv, path_of(tmp_path, tools))
    assert result.returncode == 1
    assert result.stdout == ''
    assert result.stderr == (
        f'interfaces/build.sh: building tf2_msgs ackermann_msgs needs {missing}, which is not '
        'on the PATH (Debian: apt-get install cmake g++)\n')
    assert sorted(os.listdir(venv)) == ['bin']


def test_colcon_does_not_crawl_the_interface_packages(tmp_path):
    """On a ROS installation they come from the distribution: a workspace build must not."""
    listed = subprocess.run(
        [sys.executable, '-m', 'colcon', '--log-base', str(tmp_path / 'log'), 'list',
         '--names-only', '--base-paths', str(ROOT), str(ROOT / 'interfaces')],
        capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert listed.returncode == 0, listed.stderr
    assert listed.stdout.split() == ['steer_tyre_kinematics']
