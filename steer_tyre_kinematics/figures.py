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
Figures of the steered wheel (PNG, matplotlib without pyplot, Agg canvas).

The paper's Fig. 5 (contact drift beta against delta), Fig. 6 (beta over caster and lean), Fig. 7
(camber over a full turn, against a multibody model), the steer jacking of the wheel centre and
contact point, the moment of a vertical load about the kingpin at T against the fixed contact
point T0, and the jacking height. The multibody reference is MuJoCo
(mujoco_reference.MujocoWheel). Needs the validation extra: pip install
steer_tyre_kinematics[validation].
"""

from dataclasses import replace
import math
import os

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
import numpy as np

from .axle import ACKERMANN_PERCENTAGE_MIN_ANGLE
from .axle import bicycle_angle
from .axle import solve_axle
from .axle import steering_wheel_torque
from .files import atomic_output
from .kinematics import contact_drift
from .kinematics import kingpin_moment_at
from .kinematics import paper_camber_eq15
from .kinematics import paper_contact_drift_eq21
from .kinematics import paper_original_contact_height_eq18
from .kinematics import road_wheel_angle_reach
from .kinematics import small_angle_camber
from .kinematics import solve
from .mujoco_reference import MujocoAxle
from .mujoco_reference import MujocoWheel
from .parameters import DEFAULTS

FIGURE_FILES = ('contact_drift_vs_steering.png', 'contact_drift_over_kingpin.png',
                'camber_full_turn.png', 'steer_jacking.png', 'kingpin_moment_vertical_load.png',
                'jacking_height.png', 'road_wheel_angle.png')

# (phi, theta) in deg of the steep kingpin of the road-wheel figure, whose psi has a reach.
STEEP_KINGPIN_DEG = (-60.0, 20.0)

# N: F_z of the kingpin-moment figure, the ground's vertical force on the tyre (upwards).
DEFAULT_VERTICAL_LOAD = DEFAULTS['vertical_load']

MUJOCO_STYLE = {'linestyle': 'none', 'marker': 'o', 'markersize': 5, 'markerfacecolor': 'none',
                'color': 'black', 'label': 'MuJoCo reference'}

# (phi, theta) in deg of the extra kingpin orientations of the camber figure.
CAMBER_ORIENTATIONS_DEG = ((-15.0, 0.0), (0.0, 15.0), (-25.0, 25.0))


def describe(geometry):
    """
    Return a one-line description of a KingpinGeometry, angles in deg, lengths in mm.

    The static camber and toe are named only when the wheel has them.
    """
    mounting = (f', static camber {math.degrees(geometry.static_camber):g} deg, '
                f'toe {math.degrees(geometry.static_toe):g} deg' if geometry.mounting else '')
    return (f'phi = {math.degrees(geometry.caster_angle):g} deg, '
            f'theta = {math.degrees(geometry.lean_angle):g} deg, '
            f's_a = {1e3 * geometry.kingpin_offset_x:g} mm, '
            f's_b = {1e3 * geometry.kingpin_offset_y:g} mm, '
            f'R_w = {1e3 * geometry.wheel_radius:g} mm{mounting}')


def _marker_angles(deltas, count=31):
    """Return at most count of the steering angles, evenly spread, for the reference markers."""
    return deltas[np.unique(np.linspace(0, len(deltas) - 1, min(count, len(deltas))).round()
                            .astype(int))]


def vertical_load_torques(axle, state, vertical_loads):
    """
    Return the steering-wheel torques (Q, Q_T0), N m, of the two wheels' vertical loads.

    state: axle.solve_axle's AxleState; vertical_loads (F_zL, F_zR), N, the ground's upward
    force on each tyre. Q puts each load at the wheel's contact point T (exact), Q_T0 at its
    original contact point T0 (the fixed-contact assumption): axle.steering_wheel_torque of
    the kingpin moments kinematics.kingpin_moment_at; positive turns the steering wheel left.
    """
    return tuple(steering_wheel_torque(state, [
        kingpin_moment_at(side, getattr(wheel, point), (0.0, 0.0, load))
        for side, wheel, load in zip(axle.sides, state.wheels, vertical_loads)])
        for point in ('contact_point', 'original_contact_point'))


# Central differences of virtual_work_torque: the step in theta, rad, at most this, and at
# most this share of the distance to the nearer end of the reach, where delta(theta) has a
# square-root singularity (the tie rod toggles).
VIRTUAL_WORK_STEP = 1e-5
VIRTUAL_WORK_STEP_SHARE = 1e-3


def virtual_work_torque(axle, thetas, vertical_loads):
    """
    Return -d(F_zL h_L + F_zR h_R)/d(theta), N m, by central differences of the jacking heights.

    thetas: steering-wheel angles (rad, array) within the reach; vertical_loads (F_zL, F_zR),
    N. The virtual work of vertical loads: what Q (vertical_load_torques) must be. The step is
    VIRTUAL_WORK_STEP, or VIRTUAL_WORK_STEP_SHARE of the distance to the nearer end of the
    reach where that is smaller; the truncation error is O(step^2).
    """
    thetas = np.asarray(thetas, dtype=float)
    low, high = axle.reach
    step = np.minimum(VIRTUAL_WORK_STEP,
                      VIRTUAL_WORK_STEP_SHARE * np.minimum(thetas - low, high - thetas))

    def energy(angles):
        state = solve_axle(axle, angles)
        return sum(load * wheel.jacking_height
                   for load, wheel in zip(vertical_loads, state.wheels))

    return (energy(thetas - step) - energy(thetas + step)) / (2.0 * step)


def save_figure(figure, path):
    """Write figure to path as PNG, atomically (temporary sibling and rename); return path."""
    FigureCanvasAgg(figure)
    with atomic_output(path) as stream:
        figure.savefig(stream, format='png', dpi=110)
    return path


def contact_drift_vs_steering(geometry, deltas, path):
    """Plot beta against delta (paper Fig. 5): this model, MuJoCo and eq. (21); return path."""
    phi, theta = geometry.caster_angle, geometry.lean_angle
    beta = contact_drift(phi, theta, deltas)
    marker_deltas = _marker_angles(deltas)
    reference = MujocoWheel(geometry).solve_many(marker_deltas)
    figure = Figure(figsize=(8, 5.5))
    axes = figure.add_subplot()
    axes.plot(np.degrees(deltas), np.degrees(beta), label='this model (exact)')
    axes.plot(np.degrees(deltas), np.copysign(np.degrees(
        paper_contact_drift_eq21(phi, theta, deltas)), beta), linestyle='--',
        label='paper eq. (21), acos: unsigned, drawn with the sign of this model')
    axes.plot(np.degrees(marker_deltas), np.degrees(reference.contact_drift), **MUJOCO_STYLE)
    axes.axhline(0.0, color='grey', linewidth=0.5)
    axes.set_title(f'Contact drift along the rim (paper Fig. 5)\n{describe(geometry)}',
                   fontsize=10)
    axes.set_xlabel('steering angle delta [deg], positive steers left')
    axes.set_ylabel('contact drift beta [deg], positive: T ahead of T0 (+x_w)')
    axes.grid(True, alpha=0.3)
    axes.legend()
    return save_figure(figure, path)


def contact_drift_over_kingpin(geometry, path, delta=math.radians(-45.0), limit_deg=30.0):
    """Plot beta over (phi, theta) at one delta (paper Fig. 6) as filled contours; return path."""
    angles = np.radians(np.linspace(-limit_deg, limit_deg, 121))
    phi, theta = np.meshgrid(angles, angles, indexing='xy')
    beta = np.degrees(contact_drift(phi, theta, delta))
    figure = Figure(figsize=(7.5, 6))
    axes = figure.add_subplot()
    filled = axes.contourf(np.degrees(phi), np.degrees(theta), beta, levels=20, cmap='coolwarm')
    lines = axes.contour(np.degrees(phi), np.degrees(theta), beta, levels=filled.levels[::2],
                         colors='black', linewidths=0.5)
    axes.clabel(lines, fmt='%.0f', fontsize=8)
    figure.colorbar(filled, ax=axes, label='contact drift beta [deg]')
    axes.plot(math.degrees(geometry.caster_angle), math.degrees(geometry.lean_angle), 'k*',
              markersize=12, linestyle='none', label='the given geometry')
    axes.set_title(f'Contact drift over the kingpin orientation (paper Fig. 6), '
                   f'delta = {math.degrees(delta):g} deg', fontsize=10)
    axes.set_xlabel('caster angle phi [deg], negative: top of the kingpin rearwards')
    axes.set_ylabel('lean angle theta [deg], positive: top towards -y')
    axes.legend(loc='upper right')
    return save_figure(figure, path)


def camber_full_turn(geometry, path):
    """Plot camber over a full turn for several kingpins (paper Fig. 7); return path."""
    orientations = [(geometry.caster_angle, geometry.lean_angle)] + [
        (math.radians(phi), math.radians(theta)) for phi, theta in CAMBER_ORIENTATIONS_DEG]
    deltas = np.radians(np.arange(0.0, 361.0, 1.0))
    marker_deltas = np.radians(np.arange(0.0, 361.0, 15.0))
    figure = Figure(figsize=(11, 8))
    figure.suptitle('Camber over a full turn of the steering (paper Fig. 7)')
    for index, (phi, theta) in enumerate(orientations):
        axes = figure.add_subplot(2, 2, index + 1)
        kingpin = replace(geometry, caster_angle=phi, lean_angle=theta)
        reference = MujocoWheel(kingpin).solve_many(marker_deltas)
        axes.plot(np.degrees(deltas), np.degrees(solve(kingpin, deltas).camber), linewidth=2.5,
                  label='this model')
        axes.plot(np.degrees(deltas), np.degrees(paper_camber_eq15(phi, theta, deltas)),
                  linestyle='--', color='gold', label='paper eq. (15)')
        axes.plot(np.degrees(deltas), np.degrees(small_angle_camber(phi, theta, deltas)),
                  linestyle=':', color='red', linewidth=2, label='small-angle superposition')
        axes.plot(np.degrees(marker_deltas), np.degrees(reference.camber), **MUJOCO_STYLE)
        axes.set_title(f'phi = {math.degrees(phi):g} deg, theta = {math.degrees(theta):g} deg'
                       + (' (the given geometry)' if index == 0 else ''), fontsize=10)
        axes.set_xlabel('steering angle delta [deg]')
        axes.set_ylabel('camber gamma [deg]')
        axes.set_xticks(np.arange(0, 361, 60))
        axes.grid(True, alpha=0.3)
        axes.legend(fontsize=8)
    figure.tight_layout()
    return save_figure(figure, path)


def steer_jacking(geometry, deltas, path):
    """Plot the height changes of the wheel centre, T0 and contact point T against delta."""
    state = solve(geometry, deltas)
    marker_deltas = _marker_angles(deltas)
    reference = MujocoWheel(geometry).solve_many(marker_deltas)
    radius = geometry.wheel_radius
    degrees = np.degrees(deltas)
    figure = Figure(figsize=(8, 5.5))
    axes = figure.add_subplot()
    axes.plot(degrees, 1e3 * state.wheel_center[:, 2], label='wheel centre W: z_W (this model)')
    axes.plot(degrees, 1e3 * (state.contact_point[:, 2] + radius),
              label='contact point T: z_T + R_w (this model)')
    axes.plot(degrees, 1e3 * (paper_original_contact_height_eq18(geometry, deltas) + radius),
              linestyle='--', label='original contact point T0: z_T0 + R_w (paper eq. 18)')
    axes.plot(np.degrees(marker_deltas), 1e3 * reference.wheel_center[:, 2], **MUJOCO_STYLE)
    axes.plot(np.degrees(marker_deltas), 1e3 * (reference.contact_point[:, 2] + radius),
              **{**MUJOCO_STYLE, 'label': None})
    axes.axhline(0.0, color='grey', linewidth=0.5)
    axes.set_title('Steer jacking: heights in frame C relative to delta = 0; the car rises by '
                   f'-(z_T + R_w)\n{describe(geometry)}', fontsize=10)
    axes.set_xlabel('steering angle delta [deg], positive steers left')
    axes.set_ylabel('height change [mm]')
    axes.grid(True, alpha=0.3)
    axes.legend()
    return save_figure(figure, path)


def _check_vertical_load(vertical_load):
    """Raise ValueError unless vertical_load (N) is a finite number > 0."""
    if not (math.isfinite(vertical_load) and vertical_load > 0.0):
        raise ValueError(f'vertical_load must be a finite number > 0 N, got {vertical_load!r}')


def kingpin_moment_of_load(geometry, deltas, path, vertical_load=DEFAULT_VERTICAL_LOAD):
    """
    Plot the moment about the kingpin of a vertical load at T and at T0 against delta.

    The load F = (0, 0, vertical_load) (N, > 0: the ground pushes the tyre up) acts at the
    contact point T (exact) or at the rim point T0 carried with the wheel (the fixed-contact
    assumption); moments in N m, right-handed about u (positive towards positive delta), over
    deltas (rad), with MuJoCo's generalised forces; below, their difference, also as a lever
    arm in mm. Return path.
    """
    _check_vertical_load(vertical_load)
    load = (0.0, 0.0, vertical_load)
    state = solve(geometry, deltas)
    exact = kingpin_moment_at(geometry, state.contact_point, load)
    fixed = kingpin_moment_at(geometry, state.original_contact_point, load)
    marker_deltas = _marker_angles(deltas)
    wheel = MujocoWheel(geometry)
    reference = wheel.solve_many(marker_deltas)
    reference_exact = wheel.kingpin_moment_many(marker_deltas, load,
                                                points=reference.contact_point)
    reference_fixed = wheel.kingpin_moment_many(marker_deltas, load,
                                                points=reference.original_contact_point)
    degrees, marker_degrees = np.degrees(deltas), np.degrees(marker_deltas)
    figure = Figure(figsize=(8, 7.5))
    moments, difference = figure.subplots(2, 1, sharex=True, height_ratios=(2, 1))
    moments.plot(degrees, exact, label='load at the contact point T (this model)')
    moments.plot(degrees, fixed, linestyle='--',
                 label='load at the fixed rim point T0 (this model)')
    moments.plot(marker_degrees, reference_exact, **MUJOCO_STYLE)
    moments.plot(marker_degrees, reference_fixed, **{**MUJOCO_STYLE, 'label': None})
    moments.axhline(0.0, color='grey', linewidth=0.5)
    moments.set_title(f'Moment of a vertical load of {vertical_load:g} N about the kingpin\n'
                      f'{describe(geometry)}', fontsize=10)
    moments.set_ylabel('kingpin moment M [N m], positive towards +delta')
    moments.grid(True, alpha=0.3)
    moments.legend()
    difference.plot(degrees, exact - fixed, color='tab:red', label='M(T) - M(T0) (this model)')
    difference.plot(marker_degrees, reference_exact - reference_fixed, **MUJOCO_STYLE)
    difference.axhline(0.0, color='grey', linewidth=0.5)
    difference.secondary_yaxis('right', functions=(
        lambda moment: 1e3 * moment / vertical_load, lambda arm: 1e-3 * arm * vertical_load)
    ).set_ylabel('lever arm [mm]')
    difference.set_xlabel('steering angle delta [deg], positive steers left')
    difference.set_ylabel('difference [N m]')
    difference.grid(True, alpha=0.3)
    difference.legend()
    figure.tight_layout()
    return save_figure(figure, path)


def jacking_height(geometry, deltas, path):
    """
    Plot the jacking height h = -R_w - z_T (mm, positive: the body rises) against delta.

    With the height -R_w - z_T0 of the fixed rim point T0 (paper eq. 18), and MuJoCo's h and
    -R_w - z_T0 of its pose, over deltas (rad). Return path.
    """
    state = solve(geometry, deltas)
    radius = geometry.wheel_radius
    marker_deltas = _marker_angles(deltas)
    reference = MujocoWheel(geometry).solve_many(marker_deltas)
    degrees, marker_degrees = np.degrees(deltas), np.degrees(marker_deltas)
    figure = Figure(figsize=(8, 5.5))
    axes = figure.add_subplot()
    axes.plot(degrees, 1e3 * state.jacking_height, label='contact point T: h (this model)')
    axes.plot(degrees, -1e3 * (radius + paper_original_contact_height_eq18(geometry, deltas)),
              linestyle='--', label='fixed rim point T0: -R_w - z_T0 (paper eq. 18)')
    axes.plot(marker_degrees, 1e3 * reference.jacking_height, **MUJOCO_STYLE)
    axes.plot(marker_degrees, -1e3 * (radius + reference.original_contact_point[:, 2]),
              **{**MUJOCO_STYLE, 'label': None})
    axes.axhline(0.0, color='grey', linewidth=0.5)
    axes.set_title('Jacking height h = -R_w - z_T, the rise of the body at this wheel; a vertical '
                   f'load F_z has\nthe kingpin moment -F_z dh/d(delta)\n{describe(geometry)}',
                   fontsize=10)
    axes.set_xlabel('steering angle delta [deg], positive steers left')
    axes.set_ylabel('jacking height h [mm], positive: the body rises')
    axes.grid(True, alpha=0.3)
    axes.legend()
    return save_figure(figure, path)


def road_wheel_angle(geometry, path):
    """
    Plot the road-wheel angle psi against delta over a turn: this geometry and a steep kingpin.

    psi = atan2(r21, r11), the heading of the wheel in the ground plane, with MuJoCo's heading of
    its x_w; for the steep kingpin (STEEP_KINGPIN_DEG) the branch through 0 on which psi rises
    and the reach of steering_angle_from_road_wheel_angle are marked. Return path.
    """
    deltas = np.radians(np.arange(-180.0, 180.1, 0.5))
    marker_deltas = np.radians(np.arange(-180.0, 180.1, 15.0))
    steep = replace(geometry, caster_angle=math.radians(STEEP_KINGPIN_DEG[0]),
                    lean_angle=math.radians(STEEP_KINGPIN_DEG[1]))
    figure = Figure(figsize=(8, 6))
    axes = figure.add_subplot()
    for kingpin, label in ((geometry, f'this geometry: {describe(geometry)}'),
                           (steep, f'steep kingpin: phi = {STEEP_KINGPIN_DEG[0]:g} deg, '
                                   f'theta = {STEEP_KINGPIN_DEG[1]:g} deg')):
        psi = np.unwrap(solve(kingpin, deltas).road_wheel_angle)
        psi -= 2.0 * np.pi * np.round(psi[len(psi) // 2] / (2.0 * np.pi))
        line, = axes.plot(np.degrees(deltas), np.degrees(psi), label=label)
        rotation = MujocoWheel(kingpin).solve_many(marker_deltas).rotation
        heading = np.arctan2(rotation[:, 1, 0], rotation[:, 0, 0])
        nearest = np.interp(marker_deltas, deltas, psi)
        heading += 2.0 * np.pi * np.round((nearest - heading) / (2.0 * np.pi))
        axes.plot(np.degrees(marker_deltas), np.degrees(heading),
                  **{**MUJOCO_STYLE, 'label': 'MuJoCo: heading of x_w' if kingpin is steep
                     else None})
    low, high = road_wheel_angle_reach(steep)
    branch = steep._road_wheel_terms.branch
    for psi_end, delta_end in zip((low, high), branch):
        axes.plot(math.degrees(delta_end), math.degrees(psi_end), 'o', color=line.get_color())
    axes.axhspan(math.degrees(low), math.degrees(high), color=line.get_color(), alpha=0.1,
                 label=f'reach of the steep kingpin: {math.degrees(low):.2f} to '
                       f'{math.degrees(high):.2f} deg')
    axes.set_title('Road-wheel angle psi = atan2(r21, r11): the heading of the wheel in the '
                   'ground plane', fontsize=10)
    axes.set_xlabel('steering angle delta about the kingpin [deg], positive steers left')
    axes.set_ylabel('road-wheel angle psi [deg], positive left')
    axes.set_xticks(np.arange(-180, 181, 45))
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize=8)
    return save_figure(figure, path)


def write_sweep_figures(geometry, deltas, directory, vertical_load=DEFAULT_VERTICAL_LOAD):
    """
    Write the figures of FIGURE_FILES into directory; return their paths.

    deltas: the steering angles of the sweep, rad; vertical_load: F_z of the kingpin-moment
    figure, N (> 0; checked before any figure is written).
    """
    _check_vertical_load(vertical_load)
    paths = [os.path.join(directory, name) for name in FIGURE_FILES]
    contact_drift_vs_steering(geometry, deltas, paths[0])
    contact_drift_over_kingpin(geometry, paths[1])
    camber_full_turn(geometry, paths[2])
    steer_jacking(geometry, deltas, paths[3])
    kingpin_moment_of_load(geometry, deltas, paths[4], vertical_load)
    jacking_height(geometry, deltas, paths[5])
    road_wheel_angle(geometry, paths[6])
    return paths


AXLE_FIGURE_FILES = ('axle_road_wheel_angles.png', 'axle_ackermann_percentage.png',
                     'axle_steering_wheel_torque.png', 'axle_body_lift_roll.png')


def describe_axle(axle):
    """Return a two-line description of an axle.AxleGeometry, lengths in mm."""
    linkage = (f'rack linkage, {1e3 * axle.rack_gain:g} mm/rad' if axle.linkage == 'rack' else
               f'ackermann linkage, steering ratio {axle.steering_ratio:g}, '
               f'{axle.ackermann_percentage:g} %')
    return (f'{linkage}; track {1e3 * axle.track:g} mm, wheelbase {1e3 * axle.wheelbase:g} mm\n'
            f'left wheel: {describe(axle.left.kingpin)}')


def _steering_axis(axes):
    axes.set_xlabel('steering-wheel angle theta [deg], positive turns left')
    axes.grid(True, alpha=0.3)


def ideal_outer_angle(axle, inner_angle):
    """
    Return the outer road-wheel angle (rad) ideal Ackermann wants for the inner one's (rad).

    cot(psi_o*) = cot(psi_i) + sign(psi_i) track / wheelbase: both wheels' turn centres on one
    point of the rear-axle line.
    """
    sin_inner = np.sin(inner_angle)
    return np.arctan2(sin_inner, np.cos(inner_angle)
                      + axle.track / axle.wheelbase * np.abs(sin_inner))


def axle_road_wheel_angles(axle, state, reference, path):
    """
    Plot psi_L and psi_R against theta with the outer wheel's ideal-Ackermann angle; return path.

    state: solve_axle's AxleState over the sweep, reference: MujocoAxle's state at the marker
    angles. Below, the Ackermann error |psi_o| - |psi_o*|.
    """
    degrees = np.degrees(state.steering_wheel_angle)
    marker_degrees = np.degrees(reference.steering_wheel_angle)
    psi_left, psi_right = (wheel.road_wheel_angle for wheel in state.wheels)
    left_turn = state.bicycle_angle > 0.0
    inner = np.where(left_turn, psi_left, psi_right)
    figure = Figure(figsize=(8, 7.5))
    angles, error = figure.subplots(2, 1, sharex=True, height_ratios=(2, 1))
    angles.plot(degrees, np.degrees(psi_left), label='left wheel psi_L')
    angles.plot(degrees, np.degrees(psi_right), label='right wheel psi_R')
    angles.plot(degrees, np.degrees(ideal_outer_angle(axle, inner)), linestyle='--',
                color='grey', label='ideal Ackermann for the outer wheel')
    for side, label in zip(reference.road_wheel_angles, ('MuJoCo reference', None)):
        angles.plot(marker_degrees, np.degrees(side), **{**MUJOCO_STYLE, 'label': label})
    angles.set_title(f'Road-wheel angles of the steered axle\n{describe_axle(axle)}', fontsize=9)
    angles.set_ylabel('road-wheel angle psi [deg], positive left')
    angles.grid(True, alpha=0.3)
    angles.legend()
    error.plot(degrees, np.degrees(state.ackermann_error), color='tab:red')
    error.axhline(0.0, color='grey', linewidth=0.5)
    error.set_ylabel('Ackermann error [deg]\n|psi_o| - |psi_o*|')
    _steering_axis(error)
    figure.tight_layout()
    return save_figure(figure, path)


def axle_ackermann_percentage(axle, state, reference, path):
    """Plot the realised Ackermann percentage against theta, with MuJoCo's; return path."""
    psi_left, psi_right = reference.road_wheel_angles
    with np.errstate(divide='ignore', invalid='ignore'):
        mujoco_percentage = 100.0 * (1.0 / np.tan(psi_right) - 1.0 / np.tan(psi_left)) / (
            axle.track / axle.wheelbase)
        measured = np.abs(bicycle_angle(psi_left, psi_right)) >= ACKERMANN_PERCENTAGE_MIN_ANGLE
    figure = Figure(figsize=(8, 5.5))
    axes = figure.add_subplot()
    axes.plot(np.degrees(state.steering_wheel_angle), state.ackermann_percentage,
              label='100 (cot psi_R - cot psi_L) / (track / wheelbase)')
    axes.plot(np.degrees(reference.steering_wheel_angle[measured]), mujoco_percentage[measured],
              **MUJOCO_STYLE)
    axes.axhline(100.0, color='grey', linestyle='--', linewidth=0.8, label='ideal Ackermann')
    axes.axhline(0.0, color='grey', linewidth=0.5)
    axes.set_title('Realised Ackermann percentage (where |psi_b| >= 0.5 deg)\n'
                   f'{describe_axle(axle)}', fontsize=9)
    axes.set_ylabel('Ackermann [%]: 100 ideal, 0 parallel steer')
    _steering_axis(axes)
    axes.legend()
    return save_figure(figure, path)


def axle_steering_wheel_torque(axle, state, reference, vertical_loads, path):
    """
    Plot the steering-wheel torque of the vertical loads against theta: at T and at T0.

    Q of the loads at the exact contact points T and Q_T0 at the fixed rim points T0
    (vertical_load_torques), with MuJoCo's generalised forces; below, Q_T0 - Q in N m and as a
    share of abs(Q) where abs(Q) is at least a tenth of its largest. Return path.
    """
    exact, fixed = vertical_load_torques(axle, state, vertical_loads)
    degrees = np.degrees(state.steering_wheel_angle)
    marker_degrees = np.degrees(reference.steering_wheel_angle)
    figure = Figure(figsize=(8, 7.5))
    torques, difference = figure.subplots(2, 1, sharex=True, height_ratios=(2, 1))
    torques.plot(degrees, exact, label='loads at the contact points T (exact)')
    torques.plot(degrees, fixed, linestyle='--',
                 label='loads at the fixed rim points T0 (fixed-contact assumption)')
    torques.plot(marker_degrees, reference.steering_wheel_torque, **MUJOCO_STYLE)
    torques.plot(marker_degrees, reference.fixed_contact_torque, **{**MUJOCO_STYLE, 'label': None})
    torques.axhline(0.0, color='grey', linewidth=0.5)
    loads = ' and '.join(f'{load:g}' for load in vertical_loads)
    torques.set_title(f'Steering-wheel torque of vertical loads of {loads} N (left, right)\n'
                      f'{describe_axle(axle)}', fontsize=9)
    torques.set_ylabel('steering-wheel torque Q [N m], positive turns left')
    torques.grid(True, alpha=0.3)
    torques.legend(fontsize=8)
    difference.plot(degrees, fixed - exact, color='tab:red', label='Q_T0 - Q [N m]')
    difference.axhline(0.0, color='grey', linewidth=0.5)
    difference.set_ylabel('Q_T0 - Q [N m]')
    share = difference.twinx()
    with np.errstate(divide='ignore', invalid='ignore'):
        percent = np.where(np.abs(exact) >= 0.1 * np.nanmax(np.abs(exact)),
                           100.0 * (fixed - exact) / np.abs(exact), np.nan)
    share.plot(degrees, percent, color='tab:purple', linestyle=':',
               label='(Q_T0 - Q) / |Q| [%]')
    share.set_ylabel('(Q_T0 - Q) / |Q| [%]')
    lines = difference.get_lines()[:1] + share.get_lines()
    difference.legend(lines, [line.get_label() for line in lines], fontsize=8)
    _steering_axis(difference)
    figure.tight_layout()
    return save_figure(figure, path)


def axle_body_lift_roll(axle, state, reference, path):
    """Plot the body lift (mm) and roll (deg) against theta, with MuJoCo's; return path."""
    degrees = np.degrees(state.steering_wheel_angle)
    marker_degrees = np.degrees(reference.steering_wheel_angle)
    figure = Figure(figsize=(8, 7))
    lift, roll = figure.subplots(2, 1, sharex=True)
    lift.plot(degrees, 1e3 * state.body_lift, label='(h_L + h_R) / 2')
    lift.plot(marker_degrees, 1e3 * reference.body_lift, **MUJOCO_STYLE)
    lift.set_title('Body lift and roll of the steered axle (rigid tyres, no suspension)\n'
                   f'{describe_axle(axle)}', fontsize=9)
    lift.set_ylabel('body lift [mm], positive: the body rises')
    lift.grid(True, alpha=0.3)
    lift.legend()
    roll.plot(degrees, np.degrees(state.body_roll), label='atan2(h_L - h_R, track)')
    roll.plot(marker_degrees, np.degrees(reference.body_roll), **MUJOCO_STYLE)
    roll.axhline(0.0, color='grey', linewidth=0.5)
    roll.set_ylabel('body roll [deg], positive: the left side rises more')
    _steering_axis(roll)
    roll.legend()
    figure.tight_layout()
    return save_figure(figure, path)


def write_axle_figures(axle, thetas, directory, vertical_loads=(DEFAULT_VERTICAL_LOAD,) * 2):
    """
    Write the figures of AXLE_FIGURE_FILES of an axle.AxleGeometry into directory; return paths.

    thetas: the steering-wheel angles of the sweep, rad, within the axle's reach;
    vertical_loads: (F_zL, F_zR), N (> 0; checked before any figure is written), of the
    steering-wheel torque. Each figure shows MuJoCo's values (mujoco_reference.MujocoAxle) at
    up to 31 of the angles.
    """
    for load in vertical_loads:
        _check_vertical_load(load)
    thetas = np.asarray(thetas, dtype=float)
    state = solve_axle(axle, thetas)
    reference = MujocoAxle(axle).solve_many(_marker_angles(thetas), vertical_loads)
    paths = [os.path.join(directory, name) for name in AXLE_FIGURE_FILES]
    axle_road_wheel_angles(axle, state, reference, paths[0])
    axle_ackermann_percentage(axle, state, reference, paths[1])
    axle_steering_wheel_torque(axle, state, reference, vertical_loads, paths[2])
    axle_body_lift_roll(axle, state, reference, paths[3])
    return paths
