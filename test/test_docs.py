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

"""The documentation site builds with no warning (as make docs), and holds what the README did."""

from pathlib import Path
import subprocess
import sys

from documentation import headings
from documentation import PAGES
from documentation import README
import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_the_site_builds_without_a_warning(tmp_path):
    completed = subprocess.run(
        [sys.executable, '-m', 'sphinx', '-W', '--keep-going', '-E', '-q', '-b', 'html',
         str(ROOT / 'doc'), str(tmp_path / 'html')], capture_output=True, text=True,
        timeout=300)
    assert completed.returncode == 0, completed.stderr
    assert (tmp_path / 'html' / 'index.html').is_file()
    assert (tmp_path / 'html' / 'api.html').is_file()


# The headings of the README before the documentation moved into doc/: each has a home.
FORMER_README_HEADINGS = (
    'Two commands on a fresh machine', 'Frames, units and signs', 'Parameters', 'Topics',
    'TF and RViz', 'RViz markers', 'Diagnostics and logs',
    'The steered axle node: `steer_axle_node`', 'On a ROS 2 Jazzy install', 'Python API',
    'Steered axle', "The paper's eq. (21)", 'Bags: recording, replay and `steer_tyre_bag`',
    'Many bags: `--output-dir`, `--jobs`, `--scheduler`', 'Sweeps, figures and validation',
    'Reliability', 'Performance', 'Cost per input, output by output', 'Steered axle node')


@pytest.mark.parametrize('heading', FORMER_README_HEADINGS)
def test_every_former_readme_section_has_a_home(heading):
    assert heading in headings()


def test_the_readme_fits_on_a_few_screens():
    assert len(README.encode()) <= 20_000


def test_every_page_is_in_the_table_of_contents_and_the_readmes():
    index = PAGES['index']
    for page in PAGES:
        if page != 'index':
            assert f'\n{page}\n' in index, page
            # The README links the document that the validation page includes.
            linked = 'figures/VALIDATION.md' if page == 'validation' else f'{page}.md'
            assert f'(doc/{linked})' in README, page
