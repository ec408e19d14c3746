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

"""Every Python source file starts with the Apache-2.0 copyright header."""

from pathlib import Path

import pytest

from test_flake8 import PYTHON_PATHS

HEADER = (Path(__file__).read_text(encoding='utf-8').split('\n\n', 1)[0] + '\n')


def python_files():
    for path in map(Path, PYTHON_PATHS):
        yield from sorted(path.rglob('*.py')) if path.is_dir() else [path]


@pytest.mark.copyright
@pytest.mark.linter
def test_copyright():
    missing = [str(path) for path in python_files()
               if not path.read_text(encoding='utf-8').startswith(HEADER)]
    assert not missing, 'files without the copyright header:\n' + '\n'.join(missing)
