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
Validate the kinematics core against MuJoCo; write docs/VALIDATION.md and its figures.

    python scripts/validate.py            # writes docs/VALIDATION.md and docs/*.png
    python scripts/validate.py --check    # recomputes every number, compares with the doc

Every number in docs/VALIDATION.md comes from render_document(); nothing in it is typed by hand.
Needs the validation extra: pip install steer_tyre_kinematics[validation].
"""

import argparse
import difflib
import math
import os
import string
import sys

import mujoco
import numpy as np
from steer_tyre_kinematics import figures
from steer_tyre_kinematics.files import write_atomically
from steer_tyre_kinematics.kinematics import paper_camber_eq15
from steer_tyre_kinematics.kinematics import paper_contact_drift_eq21
from steer_tyre_kinematics.kinematics import paper_original_contact_height_eq18
from steer_tyre_kinematics.kinematics import small_angle_camber
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.mujoco_reference import DEFAULT_DISC_HALF_THICKNESS
from steer_tyre_kinematics.mujoco_reference import MujocoWheel
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import geometry_from_parameters
from steer_tyre_kinematics.parameters import mirrored
from steer_tyre_kinematics.sweep import steering_angles

DOCS_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, 'docs')
DOC_NAME = 'VALIDATION.md'

# The geometry grid of the left wheel; the right wheel is its mirror image (theta, s_b negated).
GRID_CASTER_DEG = (-30.0, -15.0, -5.0, 0.0, 15.0, 30.0)
GRID_LEAN_DEG = (-10.0, 0.0, 13.0, 30.0)
GRID_OFFSETS_M = ((0.0, 0.0), (0.03, -0.02), (-0.05, 0.08))
GRID_RADII_M = (0.2, 0.35)
GRID_STEERING_DEG = (-360.0, 360.0, 1.0)    # first, last (included), step
# The second error table keeps the steering angles within this lock, deg.
PRACTICAL_LOCK_DEG = 45.0
# Errors below this (m or rad) are round-off, whose digits depend on the CPU's vector math paths:
# the document shows them as '< 1e-13' so that it reads the same on every machine.
ROUNDOFF = 1e-13
# Steering angles of the eq. (21) table, deg, at the paper's example geometry.
EQ21_TABLE_DEG = (-45.0, -30.0, -15.0, -5.0, 5.0, 15.0, 30.0, 45.0)
PAPER_EXAMPLE_DELTA_DEG = 30.0
FIGURE_STEERING_DEG = (-45.0, 45.0, 1.0)

QUANTITIES = ('wheel centre', 'rotation', 'camber', 'T0 height', 'contact point', 'beta')
UNITS = {'wheel centre': 'm', 'rotation': '-', 'camber': 'rad', 'T0 height': 'm',
         'contact point': 'm', 'beta': 'rad'}
MODELS = {
    'this model (`kinematics.solve`)': QUANTITIES,
    'paper eq. (15), camber': ('camber',),
    'paper eq. (18), T0 height': ('T0 height',),
    'paper eq. (21), acos, compared as abs(beta)': ('beta',),
    'small-angle camber, sin(phi) sin(delta) - sin(theta) cos(theta) vers(delta)': ('camber',),
    'contact point fixed on the rim: T = T0': ('contact point',),
    'contact point R_w straight below the centre: T = W - R_w K': ('contact point',),
}


def grid_geometries():
    """Yield (side, KingpinGeometry) over the documented grid, left wheels then right wheels."""
    for side in ('left', 'right'):
        for radius in GRID_RADII_M:
            for caster in GRID_CASTER_DEG:
                for lean in GRID_LEAN_DEG:
                    for offset_x, offset_y in GRID_OFFSETS_M:
                        values = dict(DEFAULTS, caster_angle=math.radians(caster),
                                      lean_angle=math.radians(lean), kingpin_offset_x=offset_x,
                                      kingpin_offset_y=offset_y, wheel_radius=radius)
                        yield side, geometry_from_parameters(
                            mirrored(values) if side == 'right' else values)


def grid_steering_angles():
    """Return the steering angles of the grid, rad."""
    return steering_angles(*GRID_STEERING_DEG)


def _wrapped(angle):
    return np.abs((angle + np.pi) % (2.0 * np.pi) - np.pi)


def _distance(a, b):
    return np.linalg.norm(a - b, axis=-1)


def geometry_errors(geometry, deltas):
    """
    Return the errors of one geometry against MuJoCo at each of deltas, and where eq. 21 fails.

    Errors: {model: {quantity: (n,) error}}, 0 where eq. (21) is undefined; the second value is
    the (n,) boolean array of the steering angles at which it is.
    """
    phi, theta = geometry.caster_angle, geometry.lean_angle
    radius = geometry.wheel_radius
    model = solve(geometry, deltas)
    reference = MujocoWheel(geometry).solve_many(deltas)
    reference_t0_height = reference.wheel_center[:, 2] - radius * reference.rotation[:, 2, 2]
    eq21 = paper_contact_drift_eq21(phi, theta, deltas)
    eq21_undefined = ~np.isfinite(eq21)
    fixed_rim_point = reference.wheel_center - radius * reference.rotation[:, :, 2]
    straight_below = reference.wheel_center - np.array([0.0, 0.0, radius])
    errors = dict.fromkeys(MODELS)
    errors['this model (`kinematics.solve`)'] = {
        'wheel centre': _distance(model.wheel_center, reference.wheel_center),
        'rotation': np.abs(model.rotation - reference.rotation).max(axis=(-2, -1)),
        'camber': np.abs(model.camber - reference.camber),
        'T0 height': np.abs(model.original_contact_point[:, 2] - reference_t0_height),
        'contact point': _distance(model.contact_point, reference.contact_point),
        'beta': _wrapped(model.contact_drift - reference.contact_drift),
    }
    errors['paper eq. (15), camber'] = {'camber': np.abs(
        paper_camber_eq15(phi, theta, deltas) - reference.camber)}
    errors['paper eq. (18), T0 height'] = {'T0 height': np.abs(
        paper_original_contact_height_eq18(geometry, deltas) - reference_t0_height)}
    errors['paper eq. (21), acos, compared as abs(beta)'] = {'beta': np.where(
        eq21_undefined, 0.0, np.abs(eq21 - np.abs(reference.contact_drift)))}
    errors['small-angle camber, sin(phi) sin(delta) - sin(theta) cos(theta) vers(delta)'] = {
        'camber': np.abs(small_angle_camber(phi, theta, deltas) - reference.camber)}
    errors['contact point fixed on the rim: T = T0'] = {
        'contact point': _distance(fixed_rim_point, reference.contact_point)}
    errors['contact point R_w straight below the centre: T = W - R_w K'] = {
        'contact point': _distance(straight_below, reference.contact_point)}
    return errors, eq21_undefined


def grid_results(deltas, selections):
    """
    Return, for each selection of deltas (rad), the max errors over the grid, and counts.

    selections: boolean arrays over deltas. Each result is ({model: {quantity: error}},
    {'geometries', 'angles', 'points', 'eq21_undefined'}); MuJoCo runs once per geometry.
    """
    results = [({model: dict.fromkeys(quantities, 0.0) for model, quantities in MODELS.items()},
                {'geometries': 0, 'angles': int(np.count_nonzero(selection)), 'points': 0,
                 'eq21_undefined': 0})
               for selection in selections]
    for _, geometry in grid_geometries():
        errors, eq21_undefined = geometry_errors(geometry, deltas)
        for selection, (totals, counts) in zip(selections, results):
            for model, quantities in errors.items():
                for quantity, values in quantities.items():
                    totals[model][quantity] = max(totals[model][quantity],
                                                  float(values[selection].max()))
            counts['geometries'] += 1
            counts['points'] += counts['angles']
            counts['eq21_undefined'] += int(np.count_nonzero(eq21_undefined[selection]))
    return results


def paper_geometry():
    """Return the paper's example geometry: the node's defaults."""
    return geometry_from_parameters(DEFAULTS)


def eq21_rows(geometry, deltas_deg):
    """Return rows (delta, gamma, beta, MuJoCo beta, eq. 21 abs(beta), gap), all in deg."""
    deltas = np.radians(np.array(deltas_deg))
    model = solve(geometry, deltas)
    reference = MujocoWheel(geometry).solve_many(deltas)
    eq21 = paper_contact_drift_eq21(geometry.caster_angle, geometry.lean_angle, deltas)
    return [tuple(float(value) for value in row) for row in np.column_stack((
        deltas_deg, np.degrees(model.camber), np.degrees(model.contact_drift),
        np.degrees(reference.contact_drift), np.degrees(eq21),
        np.degrees(eq21 - np.abs(model.contact_drift))))]


def _scientific(value):
    return f'{value:.1e}'


def _error(value):
    return f'< {ROUNDOFF:.0e}' if value < ROUNDOFF else _scientific(value)


def _error_table(totals):
    titles = [f'{quantity} [{UNITS[quantity]}]' for quantity in QUANTITIES]
    header = '| model | ' + ' | '.join(titles) + ' |'
    lines = [header, '|' + ' --- |' * (len(QUANTITIES) + 1)]
    for model, quantities in totals.items():
        cells = [_error(quantities[quantity]) if quantity in quantities else ''
                 for quantity in QUANTITIES]
        lines.append(f'| {model} | ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines)


def _eq21_table(rows):
    lines = ['| delta [deg] | gamma [deg] | beta, this model [deg] | beta, MuJoCo [deg] '
             '| eq. (21) abs(beta) [deg] | eq. (21) - abs(beta) [deg] |',
             '| ---: | ---: | ---: | ---: | ---: | ---: |']
    lines.extend('| ' + ' | '.join(f'{value:.3f}' for value in row) + ' |' for row in rows)
    return '\n'.join(lines)


def _degrees_list(values):
    return ', '.join(f'{value:g}' for value in values)


def render_document():
    """Compute every number and return the text of docs/VALIDATION.md."""
    deltas = grid_steering_angles()
    practical = np.abs(deltas) <= math.radians(PRACTICAL_LOCK_DEG) + 1e-12
    (totals, counts), (practical_totals, practical_counts) = grid_results(
        deltas, (np.ones_like(practical), practical))
    geometry = paper_geometry()
    (_, example_camber, example_beta, example_mujoco_beta, example_eq21, _), = eq21_rows(
        geometry, (PAPER_EXAMPLE_DELTA_DEG,))
    first, last, step = GRID_STEERING_DEG
    fields = {
        'mujoco_version': mujoco.__version__,
        'numpy_version': np.__version__,
        'roundoff': f'{ROUNDOFF:.0e}',
        'disc_half_thickness': _scientific(DEFAULT_DISC_HALF_THICKNESS),
        'grid_caster': _degrees_list(GRID_CASTER_DEG),
        'grid_lean': _degrees_list(GRID_LEAN_DEG),
        'grid_lean_right': _degrees_list(-lean + 0.0 for lean in GRID_LEAN_DEG),
        'grid_offsets': ', '.join(f'({1e3 * x:g}, {1e3 * y:g})' for x, y in GRID_OFFSETS_M),
        'grid_offsets_right': ', '.join(f'({1e3 * x:g}, {-1e3 * y + 0.0:g})'
                                        for x, y in GRID_OFFSETS_M),
        'grid_radii': _degrees_list(1e3 * radius for radius in GRID_RADII_M),
        'grid_steering': f'{first:g} to {last:g} deg in steps of {step:g} deg',
        'geometries': counts['geometries'],
        'angles': counts['angles'],
        'points': counts['points'],
        'eq21_undefined': counts['eq21_undefined'],
        'error_table': _error_table(totals),
        'practical_lock': f'{PRACTICAL_LOCK_DEG:g}',
        'practical_angles': practical_counts['angles'],
        'practical_points': practical_counts['points'],
        'practical_eq21_undefined': practical_counts['eq21_undefined'],
        'practical_error_table': _error_table(practical_totals),
        'example_geometry': figures.describe(geometry),
        'example_delta': f'{PAPER_EXAMPLE_DELTA_DEG:g}',
        'example_camber': f'{example_camber:.3f}',
        'example_beta': f'{abs(example_beta):.3f}',
        'example_mujoco_beta': f'{abs(example_mujoco_beta):.3f}',
        'example_eq21': f'{example_eq21:.3f}',
        'example_gap': f'{example_eq21 - abs(example_beta):.3f}',
        'eq21_table': _eq21_table(eq21_rows(geometry, EQ21_TABLE_DEG)),
        'figure_steering': '{:g} to {:g} deg'.format(*FIGURE_STEERING_DEG),
    }
    fields.update(zip(('figure_drift', 'figure_kingpin', 'figure_camber', 'figure_jacking'),
                      figures.FIGURE_FILES))
    return string.Template(TEMPLATE).substitute(fields)


def write_figures(directory):
    """Write the figures of the paper's example geometry into directory; return their paths."""
    return figures.write_sweep_figures(
        paper_geometry(), steering_angles(*FIGURE_STEERING_DEG), directory)


def check(directory):
    """Return the diff of a fresh render against directory's VALIDATION.md; '' if they agree."""
    path = os.path.join(directory, DOC_NAME)
    with open(path, encoding='utf-8') as stream:
        committed = stream.read()
    fresh = render_document()
    return ''.join(difflib.unified_diff(committed.splitlines(True), fresh.splitlines(True),
                                        fromfile=path, tofile='fresh run'))


def main(argv=None):
    """Write (or with --check, compare) docs/VALIDATION.md; return the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--check', action='store_true',
                        help='recompute the numbers and compare with the committed document')
    parser.add_argument('--docs-dir', default=os.path.normpath(DOCS_DIR),
                        help='directory of VALIDATION.md and the figures (default: docs/)')
    arguments = parser.parse_args(argv)
    if arguments.check:
        try:
            difference = check(arguments.docs_dir)
        except OSError as error:
            print(f'validate.py: cannot read {DOC_NAME}: {error.strerror}', file=sys.stderr)
            return 1
        if difference:
            sys.stdout.write(difference)
            print(f'validate.py: {DOC_NAME} is out of date; run python scripts/validate.py',
                  file=sys.stderr)
            return 1
        print(f'{DOC_NAME} matches a fresh run')
        return 0
    os.makedirs(arguments.docs_dir, exist_ok=True)
    for path in write_figures(arguments.docs_dir):
        print(f'wrote {path}')
    path = os.path.join(arguments.docs_dir, DOC_NAME)
    write_atomically(path, render_document())
    print(f'wrote {path}')
    return 0


TEMPLATE = r"""# Validation of the steering-tyre kinematics

<!-- Written by `python scripts/validate.py`; do not edit. Every number below comes from that
script; `python scripts/validate.py --check` (and test/test_validation_doc.py) recomputes them
and fails when this file is out of date. -->

This package computes the pose of a road wheel steered about a tilted kingpin, its camber
gamma, the contact point T with the ground and the contact drift beta (the angle the contact
point travels along the rim), following Vo, Le, Marzbani and Jazar, "Homogeneous Transformation
and Kinematics of a Steering Tyre". This page compares it, and the closed forms printed in the
paper, with an independent multibody model built in MuJoCo.

## Method

* **This model**: `steer_tyre_kinematics.kinematics.solve`, the homogeneous transformation
  C_T_W = [R(u, delta), d_P - R d_P; 0 1] (eqs. 4-5) and the lowest point of the rigid rim.
* **Reference**: `steer_tyre_kinematics.mujoco_reference.MujocoWheel` (MuJoCo $mujoco_version):
  a body hinged about u through P = (s_a, s_b, -R_w), carrying a flat ellipsoid disc of
  semi-axes (R_w, $disc_half_thickness m, R_w). For each delta it sets `qpos`, runs
  `mj_kinematics` and reads the wheel centre (`xpos`) and rotation (`xmat`); the contact point
  is the disc point nearest a ground plane, from `mj_geomDistance`. Camber is asin(j_z) and beta
  the angle in the wheel plane from T0 = W - R_w k to T. It uses none of the core's formulas.
* **Paper's closed forms**, as printed: eq. (15) camber, eq. (18) the height z_c of the
  original contact point T0, eq. (21) cos(beta). Eq. (21) gives no sign, and for steep
  kingpins its value can leave [-1, 1], where acos is undefined: it is compared as abs(beta)
  where it is defined.
* **Classical approximations**: the small-angle superposition of the caster and lean cambers;
  and the two assumptions the paper sets out to remove: the contact point is a fixed point of
  the rim (T = T0), or it lies R_w straight below the wheel centre.

Errors are the largest over the grid: distances between points in m, angles in rad, the
rotation as the largest element of R - R_MuJoCo, angle differences wrapped to [-pi, pi]. The
height T0 of MuJoCo is z_W - R_w r33 of its pose. Errors below $roundoff are round-off (their
last digits depend on the CPU's vectorised math) and are shown as < $roundoff. Computed with
numpy $numpy_version.

## Geometry grid

| | left wheel | right wheel (mirror image) |
| --- | --- | --- |
| caster phi [deg] | $grid_caster | $grid_caster |
| lean theta [deg] | $grid_lean | $grid_lean_right |
| kingpin offsets (s_a, s_b) [mm] | $grid_offsets | $grid_offsets_right |
| wheel radius R_w [mm] | $grid_radii | $grid_radii |

Every combination: $geometries geometries. The steering angle delta runs from
$grid_steering, a full turn each way ($angles angles), so $points poses in all.

## Largest error against MuJoCo

Over the whole grid, a full turn each way:

$error_table

Eq. (21) is undefined (abs(cos(beta)) > 1) at $eq21_undefined of the $points poses.

Within the practical lock, abs(delta) <= $practical_lock deg ($practical_angles angles,
$practical_points poses; eq. (21) undefined at $practical_eq21_undefined of them):

$practical_error_table

## The eq. (21) discrepancy

For the paper's example geometry,
$example_geometry,
at delta = +$example_delta deg, the camber is $example_camber deg and the contact point drifts
abs(beta) = $example_beta deg along the rim (MuJoCo: $example_mujoco_beta deg); eq. (21) as printed
gives $example_eq21 deg, off by $example_gap deg. Eqs. (18)-(20) give
cos(beta) = (cos(delta) + u3^2 vers(delta)) / cos(gamma); the printed eq. (21) divides only
cos(delta) by cos(gamma), which is right to first order in gamma only. This package uses the
exact beta = atan2(-r31, r33) (`kinematics.contact_drift`).

$eq21_table

## Sign conventions

Frames C (fixed to the car at the centre of the unsteered wheel) and W (fixed to the wheel
centre, following the steering but not the spin) have REP-103 axes: x forward, y left, z up.
They coincide at delta = 0. The wheel plane is x_w z_w; y_w is the spin axis. The ground is the
plane z_c = -R_w; P = (s_a, s_b, -R_w) is where the kingpin meets it. The node publishes in C.

```text
  Side view from the right (y_c into the page)    Rear view, looking forward (x_c into the page)

       \   z_c                                             z_c        /
        \   ^     u: phi < 0 tilts the top                  ^        /  u: theta > 0 tilts
         \  |     of the kingpin rearwards                  |       /   the top towards -y
          \ |                                               |      /
  ---------\C-------> x_c (forward)          y_c (left) <---C-----/--------
            |\                                              |    /
            | \                                             |   /
  ==========T0=P=====  z_c = -R_w                ===========T0=P=====  z_c = -R_w
               s_a > 0: P ahead of T0                         s_b < 0: P right of T0, -y

  Top view (z_c out of the page)                  The wheel plane, from the right (y_w into it)
       x_w     x_c                                             z_w
          \    ^    delta > 0: right-handed                     ^
           \   |    about u, which points up:             .-----|-----.
            \  |    the wheel steers left               /       |       \
             \ |                                       |        W--------|---> x_w
              \|                                        \        \      /
  y_c <--------W                                          '-----+-T---'
                                                               T0    beta > 0: T, the lowest rim
                                                                     point, lies towards +x_w of T0
```

* phi, caster angle: rotation of the kingpin about y_c; phi < 0 tilts its top rearwards
  (ordinary caster, the paper's -5 deg).
* theta, lean angle: rotation of the kingpin about x_c; theta > 0 tilts its top towards -y,
  inwards for a left wheel (the paper's 13 deg). A right wheel mirrors theta and s_b.
* delta, steering angle: right-handed about u; positive steers left.
* gamma, camber: asin(j . K), positive when the spin axis y_w points upwards, i.e. the top of
  the wheel leans towards -y (inwards on a left wheel, outwards on a right one).
* beta, contact drift: signed angle in the wheel plane from T0 to T, positive towards +x_w.

## Figures

Written by the same script for the paper's example geometry; the sweep tool draws them for any
geometry (`steer_tyre_sweep --plot-dir DIR`). Steering range of Figs. 1 and 4: $figure_steering.

**Fig. 1** Contact drift beta against delta (the paper's Fig. 5): this model, eq. (21) and
MuJoCo.

![Contact drift against steering angle]($figure_drift)

**Fig. 2** Contact drift over caster and lean at delta = -45 deg (the paper's Fig. 6).

![Contact drift over the kingpin orientation]($figure_kingpin)

**Fig. 3** Camber over a full turn for four kingpin orientations (the paper's Fig. 7): this
model, eq. (15), the small-angle superposition and MuJoCo.

![Camber over a full turn]($figure_camber)

**Fig. 4** Steer jacking: the heights of the wheel centre, T0 (eq. 18) and the contact point T
relative to the unsteered wheel, with MuJoCo.

![Steer jacking]($figure_jacking)
"""


if __name__ == '__main__':
    sys.exit(main())
