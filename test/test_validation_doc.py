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

"""doc/figures/VALIDATION.md is what a fresh run of scripts/validate.py computes, with figures."""

import importlib.util
import math
from pathlib import Path
import re

from documentation import README
from documentation import section
import pytest

pytest.importorskip('mujoco')
pytest.importorskip('matplotlib')

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / 'doc' / 'figures'


def _load_validate():
    spec = importlib.util.spec_from_file_location('validate', ROOT / 'scripts' / 'validate.py')
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


validate = _load_validate()


@pytest.fixture(scope='module')
def fresh_document():
    return validate.render_document()


def test_committed_document_matches_a_fresh_run(fresh_document):
    committed = (DOCS / validate.DOC_NAME).read_text(encoding='utf-8')
    assert committed == fresh_document, (
        'doc/figures/VALIDATION.md is out of date; run python scripts/validate.py')


def test_check_mode_detects_a_stale_document(fresh_document, tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(validate, 'render_document', lambda: fresh_document)
    (tmp_path / validate.DOC_NAME).write_text(fresh_document, encoding='utf-8')
    assert validate.main(['--check', '--docs-dir', str(tmp_path)]) == 0
    stale = fresh_document.replace('5.994', '5.990', 1)
    assert stale != fresh_document
    (tmp_path / validate.DOC_NAME).write_text(stale, encoding='utf-8')
    assert validate.main(['--check', '--docs-dir', str(tmp_path)]) == 1
    assert '-gives 5.990 deg' in capsys.readouterr().out


def test_paper_example_numbers(fresh_document):
    # The paper's example (phi = -5 deg, theta = 13 deg, delta = +30 deg): eq. (21) gives 5.99 deg
    # of contact drift where the exact (and MuJoCo) value is 5.81 deg.
    match = re.search(r'abs\(beta\) = (\S+) deg along the rim \(MuJoCo: (\S+) deg\); eq\. \(21\)'
                      r' as printed\s+gives (\S+) deg', fresh_document)
    exact, mujoco, printed = (float(value) for value in match.groups())
    assert round(exact, 2) == 5.81 and round(mujoco, 2) == 5.81 and round(printed, 2) == 5.99


def test_this_model_agrees_with_mujoco_to_rounding(fresh_document):
    row = re.search(r'^\| this model \(`kinematics.solve`\) \|(.*)\|$', fresh_document, re.M)
    cells = [cell.strip() for cell in row.group(1).split('|')]
    assert cells == [f'< {validate.ROUNDOFF:.0e}'] * len(validate.QUANTITIES)
    assert validate.ROUNDOFF <= 1e-12


def test_mounted_wheels_agree_with_mujoco_to_rounding_and_the_mounting_matters(fresh_document):
    section = fresh_document.split('\n## Wheels mounted with static camber and toe\n')[1]
    for quantity, unit in validate.MOUNT_CHECKS:
        match = re.search(rf'^\| {re.escape(quantity)} \| {re.escape(unit)} \| (.+) \| (\S+) \|$',
                          section, re.M)
        assert match.group(1) == f'< {validate.ROUNDOFF:.0e}', quantity
        # Taking the wheel upright and straight misses the mounting by far more than round-off.
        assert float(match.group(2)) > 1e-4, quantity
    geometries = [geometry for _, geometry in validate.mounted_geometries()]
    assert all(geometry.mounting is not None for geometry in geometries)
    assert max(abs(geometry.static_camber) for geometry in geometries) == math.radians(5.0)
    assert max(abs(geometry.static_toe) for geometry in geometries) == math.radians(3.0)


def test_grid_is_as_documented():
    sides = [side for side, _ in validate.grid_geometries()]
    geometries = [geometry for _, geometry in validate.grid_geometries()]
    assert sides.count('left') == sides.count('right') == len(geometries) // 2
    limit = math.radians(30.0) + 1e-12
    assert max(abs(geometry.caster_angle) for geometry in geometries) <= limit
    assert max(abs(geometry.lean_angle) for geometry in geometries) <= limit
    deltas = validate.grid_steering_angles()
    assert deltas[0] == -2 * math.pi and deltas[-1] == 2 * math.pi


def test_documented_figures_are_committed(fresh_document):
    names = re.findall(r'!\[[^\]]*\]\(([^)]+)\)', fresh_document)
    assert names == list(validate.figures.FIGURE_FILES + validate.figures.AXLE_FIGURE_FILES)
    for name in names:
        data = (DOCS / name).read_bytes()
        assert data.startswith(b'\x89PNG\r\n\x1a\n') and len(data) > 10000


def test_moments_and_jacking_height_agree_with_mujoco_to_rounding(fresh_document):
    rows = {}
    for quantity, against, unit in validate.MOMENT_CHECKS:
        match = re.search(rf'^\| {re.escape(quantity)} \| {re.escape(against)} \| '
                          rf'{re.escape(unit)} \| (\S+(?: \S+)?) \|$', fresh_document, re.M)
        rows[quantity, against] = match.group(1)
    assert [rows[check[:2]] for check in validate.MOMENT_CHECKS[:3]] == [
        f'< {validate.ROUNDOFF:.0e}'] * 3
    coarse, fine = (float(rows[validate.virtual_work_check(step)[:2]])
                    for step in validate.JACKING_STEPS_RAD)
    assert validate.JACKING_STEPS_RAD == (1e-3, 1e-4)
    # Truncation error of central differences, O(step^2): a hundredth for a tenth of the step.
    assert 1e-9 < fine < 1e-7 and 80.0 < coarse / fine < 120.0


def fixed_contact_numbers(document):
    """Return {lock deg: (lever-arm error mm, median share %, opposite sign %)} of the doc."""
    lever = {int(lock): (error, opposite) for lock, error, opposite in re.findall(
        r'^\| \+-(\d+) \| ([\d.]+) \| \d+ of \d+ \| \d+ \(([\d.]+) %\) \| \d+ \([\d.]+ %\) \|$',
        document, re.M)}
    share = {int(lock): median for lock, median in re.findall(
        r'^\| (\d+) \| \d+ of \d+ \| (\d+) % \| \d+ % \|$', document, re.M)}
    assert sorted(lever) == sorted(share) == [15, 30, 45]
    return {lock: (lever[lock][0], share[lock], lever[lock][1]) for lock in lever}


def _phrase(text):
    """Return a regex of text (groups as given) that lets any whitespace wrap its lines."""
    return r'\s+'.join(text.split(' '))


def test_readme_quotes_the_fixed_contact_numbers_of_the_document(fresh_document):
    numbers = fixed_contact_numbers(fresh_document)
    intro = README.split('\n## ')[0]
    match = re.search(_phrase(
        r'by up to ([\d.]+) mm within ±30° of steering \(a median (\d+) % of the moment at ±30°\),'
        r" and within that range gets the moment's sign wrong at ([\d.]+) % of the poses and"
        r' predicts no moment at ([\d.]+) %'), intro)
    vanishing = re.search(r'^\| \+-30 \| .* \| \d+ \(([\d.]+) %\) \|$', fresh_document, re.M)
    assert match.groups() == numbers[30] + (vanishing.group(1),)
    sweeps = section('Sweeps, figures and validation')
    match = re.search(_phrase(
        r'by up to ([\d.]+), ([\d.]+) and ([\d.]+) mm within ±15°, ±30° and ±45° of steering, a'
        r' median (\d+), (\d+) and (\d+) % of the moment at 15°, 30° and 45°; within those'
        r' ranges the moment at T0 has the wrong sign at ([\d.]+), ([\d.]+) and ([\d.]+) %'),
        sweeps)
    assert match.groups() == tuple(numbers[lock][column] for column in range(3)
                                   for lock in (15, 30, 45))
    assert f'< {validate.ROUNDOFF:.0e} relative to |F| R_w' in sweeps


def test_axle_agrees_with_mujoco_within_the_issue_tolerances(fresh_document):
    section = fresh_document.split('\n## Steered axle\n')[1]
    checked = 0
    for quantity, unit, tolerance, rack_only in validate.AXLE_CHECKS:
        match = re.search(rf'^\| {re.escape(quantity)} \| {re.escape(unit)} \| [^|]+ \| '
                          r'< (\S+) \| (< (\S+)|no tie rods) \|$', section, re.M)
        rack, ackermann = float(match.group(1)), match.group(3)
        assert (ackermann is None) == rack_only
        if tolerance is not None:
            assert rack <= tolerance and (rack_only or float(ackermann) <= tolerance)
            checked += 1
    assert checked == len(validate.AXLE_CHECKS) - 1


def test_headline_rows_are_the_torques_of_the_default_car(fresh_document):
    rows = re.findall(r'^\| ([+-]\d+) \| ([+-][\d.]+) \| ([+-][\d.]+) \| ([+-][\d.]+) \| '
                      r'([+-]\d+) % \| ([+-][\d.]+), ([+-][\d.]+) \| ([\d.]+) \|$',
                      fresh_document, re.M)
    assert [int(row[0]) for row in rows] == [sign * int(angle) for angle in
                                             validate.HEADLINE_STEERING_DEG for sign in (1, -1)]
    for theta, exact, fixed, difference, share, mujoco_exact, mujoco_fixed, largest in rows:
        exact, fixed = float(exact), float(fixed)
        assert (mujoco_exact, mujoco_fixed) == (f'{exact:+.3f}', f'{fixed:+.3f}')
        assert float(difference) == pytest.approx(fixed - exact, abs=2e-3)
        assert int(share) == round(100.0 * (fixed - exact) / abs(exact))
        assert float(largest) >= abs(float(difference))
        # Caster and kingpin inclination centre the steering wheel: Q opposes theta.
        assert math.copysign(1.0, exact) == -math.copysign(1.0, int(theta))
