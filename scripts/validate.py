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
Validate the kinematics core against MuJoCo; write doc/figures/VALIDATION.md and the figures.

    python scripts/validate.py            # writes doc/figures/VALIDATION.md and doc/figures/*.png
    python scripts/validate.py --check    # recomputes every number, compares with the doc

Every number in doc/figures/VALIDATION.md comes from render_document(); nothing in it is typed
by hand.
Needs the validation extra: pip install steer_tyre_kinematics[validation].
"""

import argparse
from dataclasses import replace
import difflib
import math
import os
import string
import sys

import mujoco
import numpy as np
from steer_tyre_kinematics import figures
from steer_tyre_kinematics.axle import bicycle_angle
from steer_tyre_kinematics.axle import solve_axle
from steer_tyre_kinematics.files import write_atomically
from steer_tyre_kinematics.kinematics import kingpin_moment
from steer_tyre_kinematics.kinematics import kingpin_moment_at
from steer_tyre_kinematics.kinematics import paper_camber_eq15
from steer_tyre_kinematics.kinematics import paper_contact_drift_eq21
from steer_tyre_kinematics.kinematics import paper_original_contact_height_eq18
from steer_tyre_kinematics.kinematics import small_angle_camber
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.mujoco_reference import DEFAULT_DISC_HALF_THICKNESS
from steer_tyre_kinematics.mujoco_reference import generated_axle
from steer_tyre_kinematics.mujoco_reference import mounted_axle
from steer_tyre_kinematics.mujoco_reference import MujocoAxle
from steer_tyre_kinematics.mujoco_reference import MujocoWheel
from steer_tyre_kinematics.parameters import AXLE_DEFAULTS
from steer_tyre_kinematics.parameters import axle_from_parameters
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import geometry_from_parameters
from steer_tyre_kinematics.parameters import mirrored
from steer_tyre_kinematics.sweep import steering_angles

DOCS_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, 'doc',
                        'figures')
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
# The kingpin moment check: random wrenches on the tyre at T, every component normal with zero
# mean and these standard deviations, drawn in grid order from one generator of this seed.
WRENCH_SEED = 9
FORCE_SCALE_N = 3000.0
TORQUE_SCALE_NM = 300.0
# Steps of the central differences of MuJoCo's jacking height in the virtual-work check, rad.
JACKING_STEPS_RAD = (1e-3, 1e-4)
# The fixed-contact-point table: steering locks, deg, and lever arms abs(M) / F_z, m, below which
# a moment's sign is not compared (SIGN_FLOOR_M, a noise floor ten orders of magnitude above the
# round-off of M / F_z) and it is too small for a percentage (PERCENT_FLOOR_M).
FIXED_CONTACT_LOCKS_DEG = (15.0, 30.0, 45.0)
SIGN_FLOOR_M = 1e-6
PERCENT_FLOOR_M = 1e-3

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
# The checks of the jacking height and the kingpin moment: (what is compared, against what, unit).
JACKING_CHECK = ('jacking height h, `WheelState.jacking_height`', "-R_w - z_T of MuJoCo's T",
                 'm')

# Wheels mounted on their knuckles: every static camber and toe below (deg) on each kingpin
# orientation of the grid, with these offsets and radius, left wheels and their mirror images;
# random wrenches as above, from a generator of this seed.
MOUNT_CAMBER_DEG = (-5.0, -1.5, 2.0)
MOUNT_TOE_DEG = (-3.0, 0.5, 2.0)
MOUNT_OFFSETS_M = (0.03, -0.02)
MOUNT_RADIUS_M = 0.35
MOUNT_WRENCH_SEED = 30
# (quantity, unit): the mounted wheels' checks; the moment relative to abs(F) R_w.
MOUNT_CHECKS = (('wheel centre', 'm'), ('rotation', '-'), ('camber', 'rad'),
                ('road-wheel angle', 'rad'), ('contact point', 'm'), ('beta', 'rad'),
                ('jacking height', 'm'), ('moment of a random wrench at T', '-'))
WRENCH_CHECK = ('moment of a random wrench at T, `kingpin_moment`',
                "MuJoCo's generalised force of the wrench at its T", 'relative to abs(F) R_w')
FIXED_POINT_CHECK = ('moment of a vertical load at T0, `kingpin_moment_at`',
                     "MuJoCo's generalised force of the load at W - R_w k",
                     'relative to F_z R_w')

# The steered axle: axles drawn by mujoco_reference.generated_axle from one generator of this
# seed (rack axles first, then ackermann ones), each at AXLE_SWEEP_ANGLES steering-wheel angles
# evenly over AXLE_REACH_SHARE of its reach and AXLE_RANDOM_ANGLES drawn anywhere in it, with
# vertical loads drawn uniformly from AXLE_LOADS_N, N.
AXLE_SEED = 1515
AXLE_COUNTS = (('rack', 40), ('ackermann', 20))
# Then as many more of each, drawn after those, with their wheels mounted at random on the
# knuckles (mujoco_reference.mounted_axle, the knuckles moved too).
AXLE_MOUNTED_COUNTS = (('rack', 10), ('ackermann', 5))
AXLE_REACH_SHARE = 0.999
AXLE_SWEEP_ANGLES = 21
AXLE_RANDOM_ANGLES = 4
AXLE_LOADS_N = (2000.0, 6000.0)
# The tolerances: angles rad, lengths m, torques relative to the sum over the wheels of
# F_z R_w abs(d(delta)/d(theta)).
ANGLE_TOLERANCE = 1e-9
LENGTH_TOLERANCE = 1e-12
VIRTUAL_WORK_TOLERANCE = 1e-6
MUJOCO_TORQUE_TOLERANCE = 1e-9
TORQUE_UNIT = 'relative to sum F_z R_w abs(d(delta)/d(theta))'
# (quantity, unit, tolerance, whether only the rack linkage has it).
AXLE_CHECKS = (
    ('kingpin angles delta_L, delta_R', 'rad', ANGLE_TOLERANCE, False),
    ('road-wheel angles psi_L, psi_R (heading of x_w)', 'rad', ANGLE_TOLERANCE, False),
    ("bicycle angle psi_b (of the knuckles' headings)", 'rad', ANGLE_TOLERANCE, False),
    ('cambers gamma_L, gamma_R', 'rad', ANGLE_TOLERANCE, False),
    ("tie-rod length residual of the core's (r, delta_i) set on MuJoCo's joints", 'm',
     LENGTH_TOLERANCE, True),
    ("tie-rod length residual of the core's own hardpoints", 'm', LENGTH_TOLERANCE, True),
    ('wheel centres W_L, W_R', 'm', LENGTH_TOLERANCE, False),
    ('contact points T_L, T_R', 'm', LENGTH_TOLERANCE, False),
    ('body lift', 'm', LENGTH_TOLERANCE, False),
    ('body roll', 'rad', ANGLE_TOLERANCE, False),
    ('d(delta_i)/d(theta), relative', '-', None, False),
    ("Q of the loads at T, against MuJoCo's generalised forces", TORQUE_UNIT,
     MUJOCO_TORQUE_TOLERANCE, False),
    ("Q_T0 of the loads at T0, against MuJoCo's generalised forces", TORQUE_UNIT,
     MUJOCO_TORQUE_TOLERANCE, False),
    ('Q against -d(F_zL h_L + F_zR h_R)/d(theta), central differences', TORQUE_UNIT,
     VIRTUAL_WORK_TOLERANCE, False),
)
# The default car's figures and headline: steering-wheel angles, deg.
AXLE_FIGURE_STEERING_DEG = (-600.0, 600.0, 5.0)
HEADLINE_STEERING_DEG = (180.0, 360.0, 540.0)
HEADLINE_SWEEP_STEP_DEG = 1.0


def virtual_work_check(step):
    """Return the check of M = -F_z dh/d(delta) with central differences of step (rad)."""
    return ("MuJoCo's moment M of a vertical load at T",
            f"-F_z dh/d(delta), central differences of MuJoCo's h, step {step:g} rad",
            'relative to F_z R_w')


MOMENT_CHECKS = (JACKING_CHECK, WRENCH_CHECK, FIXED_POINT_CHECK) + tuple(
    virtual_work_check(step) for step in JACKING_STEPS_RAD)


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


def mounted_geometries():
    """Yield (side, KingpinGeometry) of the mounted wheels, left wheels then right wheels."""
    for side in ('left', 'right'):
        for caster in GRID_CASTER_DEG:
            for lean in GRID_LEAN_DEG:
                for camber in MOUNT_CAMBER_DEG:
                    for toe in MOUNT_TOE_DEG:
                        values = dict(DEFAULTS, caster_angle=math.radians(caster),
                                      lean_angle=math.radians(lean),
                                      kingpin_offset_x=MOUNT_OFFSETS_M[0],
                                      kingpin_offset_y=MOUNT_OFFSETS_M[1],
                                      wheel_radius=MOUNT_RADIUS_M,
                                      static_camber=math.radians(camber),
                                      static_toe=math.radians(toe))
                        yield side, geometry_from_parameters(
                            mirrored(values) if side == 'right' else values)


def mounted_errors(geometry, deltas, wheel, reference, rng):
    """
    Return {quantity: ((n,) error of this model, (n,) error ignoring the mounting)}.

    The quantities of MOUNT_CHECKS. wheel: the geometry's MujocoWheel; reference: its
    MujocoWheelState at deltas (rad); rng: the generator of the random wrenches. Ignoring the
    mounting: the same kingpin input with the wheel upright and straight (KingpinGeometry
    without static camber and toe).
    """
    forces = rng.normal(scale=FORCE_SCALE_N, size=deltas.shape + (3,))
    torques = rng.normal(scale=TORQUE_SCALE_NM, size=deltas.shape + (3,))
    moment = wheel.kingpin_moment_many(deltas, forces, torques, reference.contact_point)
    scale = np.linalg.norm(forces, axis=-1) * geometry.wheel_radius
    errors = []
    for candidate in (geometry, replace(geometry, static_camber=0.0, static_toe=0.0)):
        model = solve(candidate, deltas)
        errors.append({
            'wheel centre': _distance(model.wheel_center, reference.wheel_center),
            'rotation': np.abs(model.rotation - reference.rotation).max(axis=(-2, -1)),
            'camber': np.abs(model.camber - reference.camber),
            'road-wheel angle': _wrapped(model.road_wheel_angle - reference.road_wheel_angle),
            'contact point': _distance(model.contact_point, reference.contact_point),
            'beta': _wrapped(model.contact_drift - reference.contact_drift),
            'jacking height': np.abs(model.jacking_height - reference.jacking_height),
            'moment of a random wrench at T': np.abs(
                kingpin_moment(candidate, deltas, forces, torques) - moment) / scale,
        })
    return {quantity: (errors[0][quantity], errors[1][quantity]) for quantity, _ in MOUNT_CHECKS}


def mounted_results(deltas):
    """Return ({quantity: (largest error, largest ignoring the mounting)}, geometries)."""
    largest = {quantity: (0.0, 0.0) for quantity, _ in MOUNT_CHECKS}
    rng = np.random.default_rng(MOUNT_WRENCH_SEED)
    count = 0
    for _, geometry in mounted_geometries():
        wheel = MujocoWheel(geometry)
        reference = wheel.solve_many(deltas)
        for quantity, values in mounted_errors(geometry, deltas, wheel, reference, rng).items():
            largest[quantity] = tuple(max(total, float(value.max()))
                                      for total, value in zip(largest[quantity], values))
        count += 1
    return largest, count


def _mounted_table(largest):
    lines = ['| quantity | unit | this model | static camber and toe ignored |',
             '| --- | --- | --- | --- |']
    lines.extend(f'| {quantity} | {unit} | {_error(largest[quantity][0])} '
                 f'| {_scientific(largest[quantity][1])} |' for quantity, unit in MOUNT_CHECKS)
    return '\n'.join(lines)


def grid_steering_angles():
    """Return the steering angles of the grid, rad."""
    return steering_angles(*GRID_STEERING_DEG)


def _wrapped(angle):
    return np.abs((angle + np.pi) % (2.0 * np.pi) - np.pi)


def _distance(a, b):
    return np.linalg.norm(a - b, axis=-1)


def geometry_errors(geometry, deltas, reference):
    """
    Return the errors of one geometry against MuJoCo at each of deltas, and where eq. 21 fails.

    reference: MuJoCo's MujocoWheelState at deltas (rad). Errors: {model: {quantity: (n,)
    error}}, 0 where eq. (21) is undefined; the second value is the (n,) boolean array of the
    steering angles at which it is.
    """
    phi, theta = geometry.caster_angle, geometry.lean_angle
    radius = geometry.wheel_radius
    model = solve(geometry, deltas)
    reference_t0_height = reference.original_contact_point[:, 2]
    eq21 = paper_contact_drift_eq21(phi, theta, deltas)
    eq21_undefined = ~np.isfinite(eq21)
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
        'contact point': _distance(reference.original_contact_point, reference.contact_point)}
    errors['contact point R_w straight below the centre: T = W - R_w K'] = {
        'contact point': _distance(straight_below, reference.contact_point)}
    return errors, eq21_undefined


def geometry_moments(geometry, deltas, wheel, reference, rng):
    """
    Return the jacking-height and kingpin-moment errors of one geometry, and its lever arms.

    wheel: the geometry's MujocoWheel; reference: its MujocoWheelState at deltas (rad); rng:
    the numpy Generator of the random wrenches. Errors: {check: (n,) error} for MOMENT_CHECKS.
    Lever arms: the moments per unit vertical load M / F_z (m, i.e. N m per N, positive towards
    positive delta) of F = (0, 0, F_z) at MuJoCo's T and at its T0 carried with the wheel, both
    MuJoCo's generalised force on the hinge.
    """
    radius = geometry.wheel_radius
    model = solve(geometry, deltas)
    forces = rng.normal(scale=FORCE_SCALE_N, size=deltas.shape + (3,))
    torques = rng.normal(scale=TORQUE_SCALE_NM, size=deltas.shape + (3,))
    wrench_moment = wheel.kingpin_moment_many(deltas, forces, torques, reference.contact_point)
    unit_load = (0.0, 0.0, 1.0)
    exact = wheel.kingpin_moment_many(deltas, unit_load, points=reference.contact_point)
    fixed = wheel.kingpin_moment_many(deltas, unit_load, points=reference.original_contact_point)
    errors = {
        JACKING_CHECK: np.abs(model.jacking_height - reference.jacking_height),
        WRENCH_CHECK: np.abs(kingpin_moment(geometry, deltas, forces, torques) - wrench_moment)
        / (np.linalg.norm(forces, axis=-1) * radius),
        FIXED_POINT_CHECK: np.abs(
            kingpin_moment_at(geometry, model.original_contact_point, unit_load) - fixed) / radius,
    }
    for step in JACKING_STEPS_RAD:
        slope = (wheel.solve_many(deltas + step).jacking_height
                 - wheel.solve_many(deltas - step).jacking_height) / (2.0 * step)
        errors[virtual_work_check(step)] = np.abs(exact + slope) / radius
    return errors, exact, fixed


def grid_results(deltas, selections):
    """
    Return, per selection of deltas (rad), the max errors over the grid and counts; and moments.

    selections: boolean arrays over deltas. Each result is ({model: {quantity: error}},
    {'geometries', 'angles', 'points', 'eq21_undefined'}). The moments, over all of deltas, are
    ({check: error} of MOMENT_CHECKS, exact, fixed): the lever arms of geometry_moments stacked
    into (geometries, n) arrays, m. MuJoCo builds one model per geometry.
    """
    results = [({model: dict.fromkeys(quantities, 0.0) for model, quantities in MODELS.items()},
                {'geometries': 0, 'angles': int(np.count_nonzero(selection)), 'points': 0,
                 'eq21_undefined': 0})
               for selection in selections]
    moment_errors = dict.fromkeys(MOMENT_CHECKS, 0.0)
    lever_arms = []
    rng = np.random.default_rng(WRENCH_SEED)
    for _, geometry in grid_geometries():
        wheel = MujocoWheel(geometry)
        reference = wheel.solve_many(deltas)
        errors, eq21_undefined = geometry_errors(geometry, deltas, reference)
        checks, exact, fixed = geometry_moments(geometry, deltas, wheel, reference, rng)
        for check, values in checks.items():
            moment_errors[check] = max(moment_errors[check], float(values.max()))
        lever_arms.append((exact, fixed))
        for selection, (totals, counts) in zip(selections, results):
            for model, quantities in errors.items():
                for quantity, values in quantities.items():
                    totals[model][quantity] = max(totals[model][quantity],
                                                  float(values[selection].max()))
            counts['geometries'] += 1
            counts['points'] += counts['angles']
            counts['eq21_undefined'] += int(np.count_nonzero(eq21_undefined[selection]))
    exact, fixed = (np.array(arms) for arms in zip(*lever_arms))
    return results, (moment_errors, exact, fixed)


def fixed_contact_rows(deltas, exact, fixed):
    """
    Return the rows of the fixed-contact-point tables, one dict per FIXED_CONTACT_LOCKS_DEG.

    exact, fixed: (geometries, len(deltas)) lever arms M / F_z (m) of a vertical load at T and
    at T0 (geometry_moments), deltas in rad. Each row has the 'lock' (deg) and, over the
    'poses' with abs(delta) <= lock: 'lever_error', the largest abs(exact - fixed), m;
    'signed', how many have abs(exact) >= SIGN_FLOOR_M; of these, 'opposite', how many have
    abs(fixed) >= SIGN_FLOOR_M of the other sign, and 'vanishing', how many abs(fixed) <
    SIGN_FLOOR_M. Over the 'poses_at_lock' with abs(delta) = lock, of which 'measurable' have
    abs(exact) >= PERCENT_FLOOR_M: 'median_ratio' and 'largest_ratio' of abs(exact - fixed) /
    abs(exact) over the measurable ones.
    """
    rows = []
    for lock in FIXED_CONTACT_LOCKS_DEG:
        within = np.abs(deltas) <= math.radians(lock) + 1e-12
        exact_within, fixed_within = exact[:, within], fixed[:, within]
        signed = np.abs(exact_within) >= SIGN_FLOOR_M
        fixed_signed = np.abs(fixed_within) >= SIGN_FLOOR_M
        at_lock = np.abs(np.abs(deltas) - math.radians(lock)) < 1e-12
        exact_at, fixed_at = exact[:, at_lock], fixed[:, at_lock]
        measurable = np.abs(exact_at) >= PERCENT_FLOOR_M
        ratios = np.abs(exact_at - fixed_at)[measurable] / np.abs(exact_at[measurable])
        rows.append({
            'lock': lock,
            'poses': exact_within.size,
            'lever_error': float(np.abs(exact_within - fixed_within).max()),
            'signed': int(np.count_nonzero(signed)),
            'opposite': int(np.count_nonzero(
                signed & fixed_signed & (np.sign(exact_within) != np.sign(fixed_within)))),
            'vanishing': int(np.count_nonzero(signed & ~fixed_signed)),
            'poses_at_lock': exact_at.size,
            'measurable': int(np.count_nonzero(measurable)),
            'median_ratio': float(np.median(ratios)),
            'largest_ratio': float(ratios.max()),
        })
    return rows


def example_moments(geometry, deltas_deg, vertical_load):
    """
    Return rows (delta deg, M at T, M at T0) of a vertical load (N) in MuJoCo, moments in N m.

    Both are MuJoCo's generalised force on the hinge, positive towards positive delta.
    """
    deltas = np.radians(np.array(deltas_deg))
    wheel = MujocoWheel(geometry)
    reference = wheel.solve_many(deltas)
    load = (0.0, 0.0, vertical_load)
    return [tuple(float(value) for value in row) for row in np.column_stack((
        deltas_deg, wheel.kingpin_moment_many(deltas, load, points=reference.contact_point),
        wheel.kingpin_moment_many(deltas, load, points=reference.original_contact_point)))]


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


def _moment_table(errors):
    lines = ['| quantity | against | unit | largest error |', '| --- | --- | --- | --- |']
    lines.extend(f'| {quantity} | {against} | {unit} | {_error(errors[quantity, against, unit])} |'
                 for quantity, against, unit in MOMENT_CHECKS)
    return '\n'.join(lines)


def _millimetres(length):
    return f'{1e3 * length:g} mm'


def _percentage(part, whole):
    return f'{100.0 * part / whole:.1f} %'


def _fixed_contact_table(rows):
    lines = ['| steering within [deg] | largest abs(M - M_T0) / F_z [mm] '
             f'| poses with abs(M) / F_z >= {_millimetres(SIGN_FLOOR_M)} '
             '| of these, M_T0 of the opposite sign | M_T0 below it: no moment |',
             '| ---: | ---: | ---: | ---: | ---: |']
    lines.extend(f"| +-{row['lock']:g} | {1e3 * row['lever_error']:.1f} "
                 f"| {row['signed']} of {row['poses']} "
                 f"| {row['opposite']} ({_percentage(row['opposite'], row['signed'])}) "
                 f"| {row['vanishing']} ({_percentage(row['vanishing'], row['signed'])}) |"
                 for row in rows)
    return '\n'.join(lines)


def _fixed_contact_ratio_table(rows):
    lines = ['| abs(delta) [deg] '
             f'| poses with abs(M) / F_z >= {_millimetres(PERCENT_FLOOR_M)} '
             '| median abs(M - M_T0) / abs(M) | largest |',
             '| ---: | ---: | ---: | ---: |']
    lines.extend(f"| {row['lock']:g} | {row['measurable']} of {row['poses_at_lock']} "
                 f"| {100.0 * row['median_ratio']:.0f} % | {100.0 * row['largest_ratio']:.0f} % |"
                 for row in rows)
    return '\n'.join(lines)


def _degrees_list(values):
    return ', '.join(f'{value:g}' for value in values)


def generated_axles():
    """Yield (axle, steering-wheel angles rad, vertical loads N) of the documented population."""
    rng = np.random.default_rng(AXLE_SEED)
    for mounted, counts in ((False, AXLE_COUNTS), (True, AXLE_MOUNTED_COUNTS)):
        for linkage, count in counts:
            for _ in range(count):
                axle = generated_axle(rng, linkage)
                if mounted:
                    axle = mounted_axle(axle, rng, move_origins=True)
                yield (axle, *_axle_angles_and_loads(axle, rng))


def _axle_angles_and_loads(axle, rng):
    """Return (steering-wheel angles rad, vertical loads N) of a generated axle, from rng."""
    low, high = axle.reach
    thetas = np.concatenate([
        np.linspace(AXLE_REACH_SHARE * low, AXLE_REACH_SHARE * high, AXLE_SWEEP_ANGLES),
        rng.uniform(low, high, AXLE_RANDOM_ANGLES)])
    return thetas, tuple(rng.uniform(*AXLE_LOADS_N, 2))


def axle_errors(axle, thetas, loads):
    """
    Return the errors of the axle's closed forms against MujocoAxle: {check: (n,) error}.

    thetas: steering-wheel angles (rad) within the reach; loads: (F_zL, F_zR), N. Angles are
    compared wrapped to [-pi, pi]; the rack-only checks are absent for the ackermann linkage.
    """
    state = solve_axle(axle, thetas)
    wheel = MujocoAxle(axle)
    reference = wheel.solve_many(thetas, loads)
    if np.isnan(reference.steering_angles).any():
        raise RuntimeError('MujocoAxle found no linkage pose within the reach')
    exact, fixed = figures.vertical_load_torques(axle, state, loads)
    scale = axle.wheel_radius * sum(load * np.abs(rate)
                                    for load, rate in zip(loads, state.steering_rates))

    def per_wheel(error):
        return np.maximum(*(error(side) for side in range(2)))

    def distance(field):
        return per_wheel(lambda side: _distance(getattr(state.wheels[side], field),
                                                getattr(reference.wheels[side], field)))

    names = [check[0] for check in AXLE_CHECKS]
    errors = dict(zip(names, (
        per_wheel(lambda side: _wrapped(state.steering_angles[side]
                                        - reference.steering_angles[side])),
        per_wheel(lambda side: _wrapped(state.wheels[side].road_wheel_angle
                                        - reference.wheels[side].road_wheel_angle)),
        _wrapped(state.bicycle_angle - bicycle_angle(*reference.road_wheel_angles)),
        per_wheel(lambda side: np.abs(state.wheels[side].camber
                                      - reference.wheels[side].camber)),
        None, None,
        distance('wheel_center'),
        distance('contact_point'),
        np.abs(state.body_lift - reference.body_lift),
        np.abs(state.body_roll - reference.body_roll),
        per_wheel(lambda side: np.abs(state.steering_rates[side] / reference.steering_rates[side]
                                      - 1.0)),
        np.abs(exact - reference.steering_wheel_torque) / scale,
        np.abs(fixed - reference.fixed_contact_torque) / scale,
        np.abs(exact - figures.virtual_work_torque(axle, thetas, loads)) / scale)))
    if axle.linkage == 'rack':
        errors[names[4]] = np.abs(np.array([
            wheel.tie_rod_residuals(float(rack), (float(left), float(right)))
            for rack, left, right in zip(state.rack_travel, *state.steering_angles)]))
        errors[names[5]] = per_wheel(lambda side: np.abs(_distance(
            axle.sides[side].steering_arm_point(state.steering_angles[side]),
            axle.sides[side].rack_point(state.rack_travel)) - axle.sides[side].tie_rod_length))
    else:
        del errors[names[4]], errors[names[5]]
    return errors


def axle_results():
    """
    Return the largest errors over the generated axles per linkage, and the population's counts.

    ({linkage: {check: largest error}}, {linkage: {'axles', 'poses', 'ahead', 'behind'}}).
    """
    largest = {linkage: {} for linkage, _ in AXLE_COUNTS}
    counts = {linkage: dict.fromkeys(('axles', 'poses', 'ahead', 'behind', 'mounted'), 0)
              for linkage, _ in AXLE_COUNTS}
    for axle, thetas, loads in generated_axles():
        totals, tally = largest[axle.linkage], counts[axle.linkage]
        for check, values in axle_errors(axle, thetas, loads).items():
            totals[check] = max(totals.get(check, 0.0), float(values.max()))
        tally['axles'] += 1
        tally['poses'] += thetas.size
        tally['ahead' if axle.left.tie_rod_outer[0] > 0.0 else 'behind'] += 1
        tally['mounted'] += axle.left.kingpin.mounting is not None
    return largest, counts


def _bound(value):
    """Return an error as its power-of-ten bound, '< 1e-13' for round-off (machine-proof)."""
    if value < ROUNDOFF:
        return f'< {ROUNDOFF:.0e}'
    return f'< 1e{math.floor(math.log10(value)) + 1:d}'


def _axle_table(largest):
    linkages = [linkage for linkage, _ in AXLE_COUNTS]
    lines = ['| quantity | unit | tolerance (issue 15) | '
             + ' | '.join(f'largest, {linkage}' for linkage in linkages) + ' |',
             '| --- | --- | --- |' + ' --- |' * len(linkages)]
    for quantity, unit, tolerance, rack_only in AXLE_CHECKS:
        cells = [_bound(largest[linkage][quantity]) if quantity in largest[linkage]
                 else 'no tie rods' for linkage in linkages]
        limit = '-' if tolerance is None else f'{tolerance:.0e}'
        lines.append(f'| {quantity} | {unit} | {limit} | ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines)


def default_axle():
    """Return the default car's axle and its vertical loads (F_zL, F_zR), N."""
    return axle_from_parameters(AXLE_DEFAULTS), tuple(
        AXLE_DEFAULTS[f'{side}.vertical_load'] for side in ('left', 'right'))


def headline_rows():
    """
    Return the fixed-contact rows of the default car: one dict per signed HEADLINE angle.

    'theta' (deg), 'exact' Q and 'fixed' Q_T0 (N m) of the core, 'mujoco_exact' and
    'mujoco_fixed' MuJoCo's, 'largest' abs(Q_T0 - Q) within abs(theta) <= the angle (N m,
    steps of HEADLINE_SWEEP_STEP_DEG) and 'share' (Q_T0 - Q) / abs(Q).
    """
    axle, loads = default_axle()
    limit = max(HEADLINE_STEERING_DEG)
    sweep = steering_angles(-limit, limit, HEADLINE_SWEEP_STEP_DEG)
    exact, fixed = figures.vertical_load_torques(axle, solve_axle(axle, sweep), loads)
    thetas = np.radians([sign * angle for angle in HEADLINE_STEERING_DEG for sign in (1, -1)])
    state = solve_axle(axle, thetas)
    reference = MujocoAxle(axle).solve_many(thetas, loads)
    at_exact, at_fixed = figures.vertical_load_torques(axle, state, loads)
    rows = []
    for index, theta in enumerate(np.degrees(thetas)):
        within = np.abs(np.degrees(sweep)) <= abs(theta) + 1e-9
        rows.append({
            'theta': float(theta), 'exact': float(at_exact[index]),
            'fixed': float(at_fixed[index]),
            'mujoco_exact': float(reference.steering_wheel_torque[index]),
            'mujoco_fixed': float(reference.fixed_contact_torque[index]),
            'largest': float(np.abs(fixed - exact)[within].max()),
            'share': float((at_fixed[index] - at_exact[index]) / abs(at_exact[index])),
        })
    return rows


def _headline_table(rows):
    lines = ['| theta [deg] | Q, loads at T [N m] | Q_T0, loads at T0 [N m] | Q_T0 - Q [N m] '
             '| (Q_T0 - Q) / abs(Q) | MuJoCo Q, Q_T0 [N m] '
             '| largest abs(Q_T0 - Q) within +-theta [N m] |',
             '| ---: | ---: | ---: | ---: | ---: | ---: | ---: |']
    lines.extend(f"| {row['theta']:+g} | {row['exact']:+.3f} | {row['fixed']:+.3f} "
                 f"| {row['fixed'] - row['exact']:+.3f} | {100.0 * row['share']:+.0f} % "
                 f"| {row['mujoco_exact']:+.3f}, {row['mujoco_fixed']:+.3f} "
                 f"| {row['largest']:.3f} |" for row in rows)
    return '\n'.join(lines)


def _misjudged(row):
    """Return how Q_T0 misjudges Q in a headline row, as a phrase."""
    exact, fixed = row['exact'], row['fixed']
    if np.sign(exact) != np.sign(fixed):
        verdict = 'the wrong sign'
    else:
        verdict = (f"{abs(fixed - exact):.2f} N m ({100.0 * abs(row['share']):.0f} %) too "
                   + ('little' if abs(fixed) < abs(exact) else 'much'))
    return (f"at {row['theta']:g} deg, Q_T0 = {fixed:+.2f} N m for Q = {exact:+.2f} N m: "
            f'{verdict}')


def axle_fields():
    """Return the template fields of the steered-axle section."""
    largest, counts = axle_results()
    rows = headline_rows()
    axle, loads = default_axle()
    low, high = axle.reach
    fields = {
        'axle_seed': AXLE_SEED,
        'axle_sweep_angles': AXLE_SWEEP_ANGLES,
        'axle_reach_share': f'{AXLE_REACH_SHARE:g}',
        'axle_random_angles': AXLE_RANDOM_ANGLES,
        'axle_loads': ' to '.join(f'{load:g}' for load in AXLE_LOADS_N),
        'axle_table': _axle_table(largest),
        'virtual_work_step': f'{figures.VIRTUAL_WORK_STEP:g}',
        'virtual_work_share': f'{figures.VIRTUAL_WORK_STEP_SHARE:g}',
        'default_axle': figures.describe_axle(axle).replace('\n', '; '),
        'default_loads': ' and '.join(f'{load:g}' for load in loads),
        'default_reach': f'{math.degrees(low):.1f} to {math.degrees(high):.1f}',
        'headline_table': _headline_table(rows),
        'axle_figure_steering': '{:g} to {:g} deg in steps of {:g} deg'.format(
            *AXLE_FIGURE_STEERING_DEG),
    }
    for linkage, tally in counts.items():
        fields.update({f'{linkage}_{name}': value for name, value in tally.items()})
    by_angle = {row['theta']: row for row in rows}
    for angle in HEADLINE_STEERING_DEG:
        row = by_angle[angle]
        fields[f'headline_{angle:.0f}'] = _misjudged(row)
    fields.update(zip(('figure_axle_angles', 'figure_axle_ackermann', 'figure_axle_torque',
                       'figure_axle_lift_roll'), figures.AXLE_FIGURE_FILES, strict=True))
    return fields


def render_document():
    """Compute every number and return the text of doc/figures/VALIDATION.md."""
    deltas = grid_steering_angles()
    practical = np.abs(deltas) <= math.radians(PRACTICAL_LOCK_DEG) + 1e-12
    ((totals, counts), (practical_totals, practical_counts)), (
        moment_errors, exact, fixed) = grid_results(deltas, (np.ones_like(practical), practical))
    fixed_rows = fixed_contact_rows(deltas, exact, fixed)
    mounted_largest, mounted_count = mounted_results(deltas)
    coarse_step_error, fine_step_error = (
        moment_errors[virtual_work_check(step)] for step in JACKING_STEPS_RAD)
    geometry = paper_geometry()
    (_, example_camber, example_beta, example_mujoco_beta, example_eq21, _), = eq21_rows(
        geometry, (PAPER_EXAMPLE_DELTA_DEG,))
    (_, example_right_exact, example_right_fixed), (_, example_left_exact, example_left_fixed) = (
        example_moments(geometry, (-PAPER_EXAMPLE_DELTA_DEG, PAPER_EXAMPLE_DELTA_DEG),
                        figures.DEFAULT_VERTICAL_LOAD))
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
        'force_scale': f'{FORCE_SCALE_N:g}',
        'torque_scale': f'{TORQUE_SCALE_NM:g}',
        'wrench_seed': WRENCH_SEED,
        'moment_table': _moment_table(moment_errors),
        'jacking_steps': ' and '.join(f'{step:g}' for step in JACKING_STEPS_RAD),
        'step_ratio': f'{JACKING_STEPS_RAD[0] / JACKING_STEPS_RAD[1]:g}',
        'virtual_work_ratio': f'{coarse_step_error / fine_step_error:.0f}',
        'vertical_load': f'{figures.DEFAULT_VERTICAL_LOAD:g}',
        'example_left_exact': f'{example_left_exact:+.2f}',
        'example_left_fixed': f'{example_left_fixed:+.2f}',
        'example_right_exact': f'{example_right_exact:+.2f}',
        'example_right_fixed': f'{example_right_fixed:+.2f}',
        'example_right_signs': ('the same sign' if np.sign(example_right_exact) == np.sign(
            example_right_fixed) else 'of opposite signs'),
        'axis_through_t0': sum(candidate.kingpin_offset_x == candidate.kingpin_offset_y == 0.0
                               for _, candidate in grid_geometries()),
        'sign_floor': _millimetres(SIGN_FLOOR_M),
        'sign_floor_load': f'{1e3 * SIGN_FLOOR_M * figures.DEFAULT_VERTICAL_LOAD:g}',
        'percent_floor': _millimetres(PERCENT_FLOOR_M),
        'percent_floor_load': f'{PERCENT_FLOOR_M * figures.DEFAULT_VERTICAL_LOAD:g}',
        'fixed_contact_table': _fixed_contact_table(fixed_rows),
        'fixed_contact_ratio_table': _fixed_contact_ratio_table(fixed_rows),
        'mount_camber': _degrees_list(MOUNT_CAMBER_DEG),
        'mount_camber_right': _degrees_list(-camber + 0.0 for camber in MOUNT_CAMBER_DEG),
        'mount_toe': _degrees_list(MOUNT_TOE_DEG),
        'mount_toe_right': _degrees_list(-toe + 0.0 for toe in MOUNT_TOE_DEG),
        'mount_offsets': '({:g}, {:g})'.format(*(1e3 * x for x in MOUNT_OFFSETS_M)),
        'mount_offsets_right': '({:g}, {:g})'.format(1e3 * MOUNT_OFFSETS_M[0],
                                                     -1e3 * MOUNT_OFFSETS_M[1] + 0.0),
        'mount_radius': f'{1e3 * MOUNT_RADIUS_M:g}',
        'mount_geometries': mounted_count,
        'mount_points': mounted_count * counts['angles'],
        'mount_wrench_seed': MOUNT_WRENCH_SEED,
        'mount_table': _mounted_table(mounted_largest),
    }
    fields.update(zip(('figure_drift', 'figure_kingpin', 'figure_camber', 'figure_jacking',
                       'figure_moment', 'figure_jacking_height', 'figure_road_wheel'),
                      figures.FIGURE_FILES, strict=True))
    fields.update(axle_fields())
    return string.Template(TEMPLATE).substitute(fields)


def write_figures(directory):
    """Write the figures of the paper's example geometry and the default car; return paths."""
    axle, loads = default_axle()
    return figures.write_sweep_figures(
        paper_geometry(), steering_angles(*FIGURE_STEERING_DEG), directory) + (
        figures.write_axle_figures(axle, steering_angles(*AXLE_FIGURE_STEERING_DEG), directory,
                                   loads))


def check(directory):
    """Return the diff of a fresh render against directory's VALIDATION.md; '' if they agree."""
    path = os.path.join(directory, DOC_NAME)
    with open(path, encoding='utf-8') as stream:
        committed = stream.read()
    fresh = render_document()
    return ''.join(difflib.unified_diff(committed.splitlines(True), fresh.splitlines(True),
                                        fromfile=path, tofile='fresh run'))


def main(argv=None):
    """Write (or with --check, compare) doc/figures/VALIDATION.md; return the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--check', action='store_true',
                        help='recompute the numbers and compare with the committed document')
    parser.add_argument('--docs-dir', default=os.path.normpath(DOCS_DIR),
                        help='directory of VALIDATION.md and the figures '
                        '(default: doc/figures/)')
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
  C_T_W = [R(u, delta) R0, d_P - R(u, delta) d_P; 0 1] (eqs. 4-5; R0 the wheel's mounting,
  the identity for the paper's upright, straight wheel) and the lowest point of the rigid rim.
* **Reference**: `steer_tyre_kinematics.mujoco_reference.MujocoWheel` (MuJoCo $mujoco_version):
  a knuckle body hinged about u through P = (s_a, s_b, z of the ground), carrying the wheel body
  (turned by the static toe about the vertical and then by the static camber about its own
  forward axis, `axisangle`; neither for the grid's upright wheels) with a flat ellipsoid disc
  of semi-axes (R_w, $disc_half_thickness m, R_w). The ground's height is MuJoCo's own: the z of
  the disc point nearest a ground plane at delta = 0 (-R_w for an upright wheel). For each delta
  it sets `qpos`, runs `mj_kinematics` and reads the wheel centre (`xpos`) and rotation
  (`xmat`); the contact point is the disc point nearest a ground plane, from
  `mj_geomDistance`. Camber is asin(j_z), beta the angle in the wheel plane from
  T0 = W - R_w k to T, the road-wheel angle the heading of x_w. It uses none of the core's
  formulas.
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

## Jacking height and kingpin moment against MuJoCo

The jacking height h = -R_w - z_T is how far the body must rise for the steered wheel's lowest
point to stay on the ground. The moment about the kingpin of the ground's force F and couple
tau on the tyre at T is M = u . ((T - P) x F + tau) (`kinematics.kingpin_moment`); the
fixed-contact-point assumption puts the force at T0 instead (`kinematics.kingpin_moment_at`).
MuJoCo's moment is its generalised force on the hinge: after `mj_kinematics` and `mj_comPos`,
`mj_applyFT` maps the force at a point of the wheel body and the couple through the body's
Jacobian into joint space (`MujocoWheel.kingpin_moment`); its T is MuJoCo's own contact point,
its T0 the rim point W - R_w k of its pose. Over the whole grid, a full turn each way, with a
random wrench at every pose (each component of F normal with standard deviation $force_scale N,
of tau $torque_scale N m; numpy generator seed $wrench_seed):

$moment_table

For a vertical load F = (0, 0, F_z), virtual work gives M = -F_z dh/d(delta): the load turns
the wheel towards lower h. The last rows check it with central differences of MuJoCo's h
(steps $jacking_steps rad): the error falls $virtual_work_ratio-fold for a $step_ratio-fold smaller
step, as the second-order truncation error of the difference quotient does.

## The fixed-contact-point assumption

The paper's premise is that the contact point moves along the rim as the wheel steers; the
usual model keeps it at T0, the rim point below the centre at delta = 0, carried with the
wheel. For the load's moment about the kingpin the difference is a lever arm,
abs(M - M_T0) / F_z. For the paper's example geometry and F_z = $vertical_load N, MuJoCo gives
M = $example_left_exact N m at delta = +$example_delta deg (M_T0 = $example_left_fixed N m) and
M = $example_right_exact N m at delta = -$example_delta deg (M_T0 = $example_right_fixed N m),
$example_right_signs. Over the grid, the moments of a vertical load at MuJoCo's T and at its
T0, both MuJoCo's generalised force, differ by:

$fixed_contact_table

Signs are compared where abs(M) / F_z >= $sign_floor ($sign_floor_load mN m at
$vertical_load N), ten orders of magnitude above round-off. Where the kingpin meets the ground
at T0 (s_a = s_b = 0: $axis_through_t0 of the $geometries geometries), T0 lies on the axis and
M_T0 vanishes at every delta: the assumption predicts no moment at all, and misses all of it.
As a share of the moment, at the lock, over the poses where abs(M) / F_z >= $percent_floor
($percent_floor_load N m at $vertical_load N; the share grows without bound where M crosses
zero):

$fixed_contact_ratio_table

## Wheels mounted with static camber and toe

A wheel mounted on its knuckle with static camber gamma0 and toe tau0 (`static_camber`,
`static_toe`) is W at delta = 0 turned by R0 = Rz(tau0) Rx(gamma0); the ground is the plane
through its lowest point then, z_c = -R_w cos(gamma0), and camber and road-wheel angle are
totals. Each kingpin orientation of the grid with every mounting below, against MuJoCo's
knuckle carrying the wheel body so turned (random wrenches as above, numpy generator seed
$mount_wrench_seed):

| | left wheel | right wheel (mirror image) |
| --- | --- | --- |
| static camber gamma0 [deg] | $mount_camber | $mount_camber_right |
| static toe tau0 [deg] | $mount_toe | $mount_toe_right |
| kingpin offsets (s_a, s_b) [mm] | $mount_offsets | $mount_offsets_right |
| wheel radius R_w [mm] | $mount_radius | $mount_radius |

$mount_geometries geometries at the grid's steering angles, $mount_points poses. Largest errors,
of this model and of the same kingpin with the wheel taken upright and straight (what a model
without static camber and toe gives for this wheel):

$mount_table

## Sign conventions

Frames C (fixed to the car at the centre of the unsteered wheel) and W (fixed to the wheel
centre, following the steering but not the spin) have REP-103 axes: x forward, y left, z up.
They coincide at delta = 0 for an upright, straight wheel (else W at delta = 0 is the wheel as
mounted, R0 = Rz(tau0) Rx(gamma0)). The wheel plane is x_w z_w; y_w is the spin axis. The
ground is the plane z_c = -R_w (-R_w cos(gamma0) for a cambered wheel); P = (s_a, s_b, z_c of
the ground) is where the kingpin meets it. The node publishes in C.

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
* h, jacking height: -R_w - z_T (z_c of the ground - z_T); positive: the body rises.
* M, moment about the kingpin: right-handed about u, positive towards positive delta.

## Figures

Written by the same script for the paper's example geometry; the sweep tool draws them for any
geometry (`steer_tyre_sweep --plot-dir DIR`). Steering range of Figs. 1, 4, 5 and 6:
$figure_steering.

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

**Fig. 5** The moment about the kingpin of a vertical load of $vertical_load N at the contact
point T and at the fixed rim point T0, and their difference, with MuJoCo's generalised forces.

![Kingpin moment of the vertical load]($figure_moment)

**Fig. 6** The jacking height h = -R_w - z_T, and -R_w - z_T0 of the fixed rim point, with
MuJoCo.

![Jacking height]($figure_jacking_height)

**Fig. 7** The road-wheel angle psi = atan2(r21, r11) over a turn of the steering, for this
geometry (psi reaches every heading) and a steep kingpin (its rising branch through 0 ends where
psi turns back, which bounds the reach of the inverse), with MuJoCo's heading of x_w.

![Road-wheel angle]($figure_road_wheel)

## Steered axle

The steered axle (`steer_tyre_kinematics.axle`) joins two such wheels, each about its own
kingpin in its frame C_L or C_R at y_A = +-track/2 of the axle frame A, by a linkage: a rack
and two tie rods (`rack`), or an Ackermann map of the bicycle angle (`ackermann`). Its closed
forms (the tie-rod constraint solved in cos(delta) and sin(delta), its implicit derivative,
the Ackermann map and the wheels' exact inverse) are compared with
`steer_tyre_kinematics.mujoco_reference.MujocoAxle`: a MuJoCo model of the mechanism in frame
A, with two knuckle bodies hinged about the kingpin axes through P_L and P_R (each carrying the
wheel disc above and a site at its steering-arm ball joint K_i) and a rack body on a slide
along y_A (a site at each rack-end ball joint J_i). For a steering-wheel angle it sets the
rack's travel and finds each delta_i by bisection on the sites' distance, |K_i - J_i| - l_i
(`mj_kinematics`), on the flank of that function (one rise and one fall per turn, the
extremes found to the bit by bisection on its slope from `mj_jacSite`) that carries delta = 0
at centre; the ackermann linkage's delta_i by bisection on the heading of the knuckle's x axis
(`xmat`) against the Ackermann map's road-wheel angle, along the branch through 0. Its
d(delta_i)/dr is -(dg/dr) / (dg/d(delta_i)) of g = |K_i - J_i|^2 from the two sites' Jacobians
(`mj_jacSite`), and the ackermann linkage's from the knuckle's rotational Jacobian
(`mj_jacBody`); the kingpin moment of each wheel's vertical load is MuJoCo's generalised force
on its hinge (`mj_applyFT` at MuJoCo's contact point, or at its T0), and
Q_MuJoCo = M_L d(delta_L)/d(theta) + M_R d(delta_R)/d(theta). The rack's direction (which way
it moves for a left turn) is MuJoCo's own, from the sign of the road-wheel angles' rate at
centre.

The axles are drawn by `mujoco_reference.generated_axle` (numpy generator seed $axle_seed):
track, wheelbase, wheel radius, each wheel's caster (-20 to 10 deg), lean (-5 to 20 deg,
mirrored on the right), kingpin offsets and tie-rod hardpoints drawn independently (the sides
are not mirror images), the rack ahead of or behind the axle; the geometries AxleGeometry
rejects are drawn again. $rack_axles rack axles ($rack_ahead with the rack ahead of the axle,
$rack_behind behind), $ackermann_axles ackermann axles; of them, the last $rack_mounted and
$ackermann_mounted (drawn after the others) have their wheels mounted on the knuckles with
static camber (within +-5 deg) and toe (within +-3 deg) and each knuckle's origin moved up to
2 cm each way off (0, +-track/2, 0) (`mujoco_reference.mounted_axle`; MuJoCo's wheel bodies
turned on its knuckles, as above); each at $axle_sweep_angles
steering-wheel angles evenly over $axle_reach_share of its reach and $axle_random_angles drawn
anywhere in it ($rack_poses and $ackermann_poses poses), with vertical loads drawn from
$axle_loads N per wheel. Largest errors (as a bound, a power of ten; round-off below
$roundoff is shown as < $roundoff):

$axle_table

The virtual-work row is the identity Q = -d(F_zL h_L + F_zR h_R)/d(theta) of vertical loads
with central differences of the core's jacking heights (`figures.virtual_work_torque`), the
step $virtual_work_step rad, or $virtual_work_share of the distance to the nearer end of the
reach where that is smaller (there the tie rod toggles and delta(theta) has a square-root
singularity). The torques are compared relative to the sum over the wheels of
F_z R_w abs(d(delta_i)/d(theta)), the size of the torque a lever arm R_w would give.

### The fixed-contact assumption on the steering wheel

For the default car, the rack behind the axle (config/axle.yaml: $default_axle; vertical
loads $default_loads N; reach $default_reach deg of steering-wheel angle), the torque the
wheel loads put on the steering wheel, Q with each load at its wheel's contact point T and Q_T0
with it at the fixed rim point T0 (the usual assumption), with MuJoCo's values of both:

$headline_table

Positive Q turns the steering wheel left: for theta > 0 a negative Q centres it. Of the
centring torque the driver feels, the fixed-contact assumption gives

* $headline_180,
* $headline_360,
* $headline_540,

and the same at -theta with the signs turned (the default car is its own mirror image).

**Fig. 8** The road-wheel angles of the default car against the steering-wheel angle, with
the outer wheel's ideal-Ackermann angle and the Ackermann error, and MuJoCo's headings
($axle_figure_steering).

![Road-wheel angles of the steered axle]($figure_axle_angles)

**Fig. 9** The realised Ackermann percentage, with MuJoCo's.

![Realised Ackermann percentage]($figure_axle_ackermann)

**Fig. 10** The steering-wheel torque of the vertical loads at the contact points T and at
the fixed rim points T0, with MuJoCo's generalised forces; below, their difference.

![Steering-wheel torque of the vertical loads]($figure_axle_torque)

**Fig. 11** Body lift and roll, with MuJoCo's.

![Body lift and roll]($figure_axle_lift_roll)
"""


if __name__ == '__main__':
    sys.exit(main())
