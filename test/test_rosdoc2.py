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
rosdoc2, as docs.ros.org builds the documentation, builds the site with no warning.

Where rosdoc2 is installed: on the PATH, or in .venv-rosdoc2 (make rosdoc2 makes it); skipped
otherwise. rosdoc2 does not stop on a warning, so its output is read for them; the site it
builds has the API page filled in from the docstrings, the front page's quick start and figure,
and every link resolving.
"""

import os
from pathlib import Path
import re
import shutil
import subprocess

from links import broken_html_links
from links import references
import pytest

ROOT = Path(__file__).resolve().parents[1]
ROSDOC2 = shutil.which('rosdoc2', path=os.pathsep.join(
    [str(ROOT / '.venv-rosdoc2' / 'bin'), os.environ.get('PATH', '')]))
WARNING = re.compile(r'\b(WARNING|ERROR|CRITICAL|SEVERE)\b')

pytestmark = pytest.mark.skipif(
    ROSDOC2 is None, reason='rosdoc2 is not installed (make rosdoc2 installs it in .venv-rosdoc2)')


@pytest.fixture(scope='module')
def site(tmp_path_factory):
    work = tmp_path_factory.mktemp('rosdoc2')
    # rosdoc2 runs sphinx-apidoc from the PATH: its own, beside it.
    environment = dict(os.environ, PATH=os.pathsep.join(
        [os.path.dirname(ROSDOC2), os.environ.get('PATH', '')]))
    completed = subprocess.run(
        [ROSDOC2, 'build', '--package-path', str(ROOT), '--doc-build-directory',
         str(work / 'build'), '--output-directory', str(work / 'output'),
         '--cross-reference-directory', str(work / 'cross_reference')],
        capture_output=True, text=True, cwd=work, env=environment, timeout=600)
    output = completed.stdout + completed.stderr
    assert completed.returncode == 0, output
    return work / 'output' / 'steer_tyre_kinematics', output


def test_rosdoc2_builds_the_site_without_a_warning(site):
    _, output = site
    assert [line for line in output.splitlines() if WARNING.search(line)] == []


def test_its_api_page_is_the_docstrings(site):
    pages, _ = site
    ids = references(pages / 'api.html').ids
    assert {'module-steer_tyre_kinematics.kinematics', 'steer_tyre_kinematics.kinematics.solve',
            'steer_tyre_kinematics.bag.convert_bags'} <= ids


def test_its_front_page_has_the_quick_start_and_the_figure(site):
    pages, _ = site
    front = references(pages / 'index.html')
    assert {'two-commands-on-a-fresh-machine', 'on-a-ros-2-jazzy-install'} <= front.ids
    assert '_images/axle_steering_wheel_torque.png' in front.addresses


def test_every_link_of_its_site_resolves(site):
    pages, _ = site
    assert broken_html_links(pages) == []
