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
An independent multibody reference for the kinematics core, built in MuJoCo.

The MuJoCo world frame is C. The knuckle is a body hinged about the kingpin unit vector u; the
wheel is a body fixed to the knuckle as mounted: a body turned about the vertical by the static
toe tau0 (axisangle), and in it the wheel body turned about its own forward axis by the static
camber gamma0; the wheel's body frame is W (C itself at delta = 0 for an upright, straight
wheel). The wheel disc is a flat ellipsoid with semi-axes (R_w, h, R_w), h = 1e-8 m by default.
The ground height is MuJoCo's own: the height of the disc's point nearest a ground plane at
delta = 0 (-R_w for an upright wheel), measured with a first model; the hinge passes through
P = (s_a, s_b, that height). The ground plane itself is placed far enough below that it never
touches the disc.

For a steering angle delta the reference sets qpos = delta, runs mj_kinematics and reads

* the wheel pose from the wheel body's xpos (wheel centre W) and xmat (rotation W -> C),
* the contact point T as the point of the disc nearest the ground, from mj_geomDistance,
* camber gamma = asin(j_z), j the spin axis y_w (second column of xmat),
* the original contact point T0 = W - R_w k, the rim point below W at delta = 0, carried with
  the wheel (k the third column of xmat),
* contact drift beta, the signed angle in the wheel plane from T0 to T, positive towards +x_w,
* jacking height h = (the ground height) - z_T, how far the body must rise for T to stay on the
  ground,
* road-wheel angle psi = atan2(i_y, i_x), the heading of the wheel body's x axis.

kingpin_moment() gives the moment about the kingpin of a wrench on the wheel as MuJoCo's
generalised force on the hinge: after mj_kinematics and mj_comPos (which mj_jac needs),
mj_applyFT maps a force at a point of the wheel body and a couple through the body's Jacobian
into joint space; the hinge's entry is the moment, right-handed about its axis u.

None of the core's closed forms or its rotation matrix is used. MuJoCo's plane-ellipsoid distance
evaluates the ellipsoid's support point in closed form, so T is exact up to the disc's thickness:
it lies off the rim by about h^2 / R_w (1e-16 m for the default h and R_w = 0.3 m), where a
cylinder of half-thickness h would return a point of its edge, h off the wheel plane.

MuJoCo is an optional dependency: pip install steer_tyre_kinematics[validation].
"""

from dataclasses import replace
import math
from typing import NamedTuple

import numpy as np

DEFAULT_DISC_HALF_THICKNESS = 1e-8
"""m: semi-axis of the ellipsoidal disc along the spin axis y_w."""


class MujocoWheelState(NamedTuple):
    """Kinematic state of the steered wheel according to MuJoCo; vectors in C, in m."""

    wheel_center: np.ndarray
    """(..., 3): origin of W, the body's xpos."""
    rotation: np.ndarray
    """(..., 3, 3): maps W coordinates to C, the body's xmat."""
    camber: object
    """gamma, rad: asin(j_z); float, or array of the shape of the steering angles."""
    contact_point: np.ndarray
    """(..., 3): T, the point of the disc nearest the ground."""
    contact_drift: object
    """beta, rad: angle in the wheel plane from T0 to T, positive towards +x_w."""
    original_contact_point: np.ndarray
    """(..., 3): T0 = W - R_w k, the rim point below W at delta = 0, carried with the wheel."""
    jacking_height: object
    """h, m: the zero-steer ground height - z_T, the rise of the body that keeps T on the
    ground; positive: it rises."""
    road_wheel_angle: object
    """psi, rad: atan2(xmat_yx, xmat_xx), the heading of the wheel body's x axis."""


_FIELD_SHAPES = {'wheel_center': (3,), 'rotation': (3, 3), 'camber': (), 'contact_point': (3,),
                 'contact_drift': (), 'original_contact_point': (3,), 'jacking_height': (),
                 'road_wheel_angle': ()}


def _import_mujoco():
    try:
        import mujoco
    except ImportError as error:
        raise ImportError(
            'the MuJoCo reference needs the mujoco package: '
            "pip install 'steer_tyre_kinematics[validation]'") from error
    return mujoco


def _xml_floats(*values):
    return ' '.join(repr(float(value)) for value in values)


def _ground_placement(kingpins):
    """
    Return (z of the ground plane, mj_geomDistance's distmax), m, below wheels of kingpins.

    kingpins: KingpinGeometry of wheels whose discs are centred at the origin of their frame C
    at delta = 0. Every disc point lies within |P| + R_w of P, and rotating about the axis
    through P keeps it there: the disc stays above z = P_z - |P| - R_w. The ground goes 1 m
    lower than the lowest of these.
    """
    reach = max(math.hypot(*kingpin.ground_point) + kingpin.wheel_radius for kingpin in kingpins)
    ground_height = -kingpins[0].wheel_radius - reach - 1.0
    return ground_height, 2.0 * (reach - ground_height)


def _mounted_wheel(prefix, geometry, disc_half_thickness):
    """
    Return the MJCF of the wheel as mounted, to nest in its knuckle: bodies and the disc.

    {prefix}toe turns about the knuckle's z axis by the static toe, {prefix}wheel (frame W) in
    it about its own x axis by the static camber (rad: the model's compiler angle); the disc
    {prefix}disc is the wheel body's.
    """
    radius = geometry.wheel_radius
    return f"""
      <body name="{prefix}toe" axisangle="0 0 1 {geometry.static_toe!r}">
        <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
        <body name="{prefix}wheel" axisangle="1 0 0 {geometry.static_camber!r}">
          <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
          <geom name="{prefix}disc" type="ellipsoid"
                size="{_xml_floats(radius, disc_half_thickness, radius)}"/>
        </body>
      </body>"""


def _zero_steer_ground_heights(mujoco, mjcf, prefixes, max_distance):
    """
    Return the z (m, world frame) of each wheel's disc point nearest the ground at qpos = 0.

    mjcf: a model's text whose wheels are {prefix}wheel with discs {prefix}disc; its hinges may
    pass anywhere, as they do not move the wheels at qpos = 0.
    """
    model = mujoco.MjModel.from_xml_string(mjcf)
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    return [float(_WheelBody(model, f'{prefix}wheel', f'{prefix}disc', 0.0, max_distance,
                             0.0).contact_point(mujoco, data)[2]) for prefix in prefixes]


class _WheelBody:
    """A body of a model carrying a wheel disc, and what MujocoWheelState reads of it."""

    def __init__(self, model, body, disc, radius, max_distance, ground_height):
        self.model = model
        self.body = model.body(body).id
        self.disc = model.geom(disc).id
        self.ground = model.geom('ground').id
        self.radius = radius
        self.max_distance = max_distance
        self.ground_height = ground_height
        """m: z of the disc's point nearest the ground at delta = 0, the jacking's zero."""

    def contact_point(self, mujoco, data):
        """Return T (m, world frame) of the current pose: the disc point nearest the ground."""
        fromto = np.zeros(6)
        distance = mujoco.mj_geomDistance(self.model, data, self.disc, self.ground,
                                          self.max_distance, fromto)
        if not distance < self.max_distance:
            raise RuntimeError(f'mj_geomDistance found no distance below {self.max_distance} m')
        return fromto[:3].copy()

    def state(self, mujoco, data):
        """Return the MujocoWheelState of the current pose (after mj_kinematics), world frame."""
        wheel_center = data.xpos[self.body].copy()
        rotation = data.xmat[self.body].reshape(3, 3).copy()
        contact_point = self.contact_point(mujoco, data)
        axis_x, spin_axis, axis_z = rotation.T
        rim_vector = contact_point - wheel_center
        return MujocoWheelState(
            wheel_center=wheel_center,
            rotation=rotation,
            camber=math.asin(min(1.0, max(-1.0, spin_axis[2]))),
            contact_point=contact_point,
            contact_drift=math.atan2(rim_vector @ axis_x, -(rim_vector @ axis_z)),
            original_contact_point=wheel_center - self.radius * axis_z,
            jacking_height=float(self.ground_height - contact_point[2]),
            road_wheel_angle=math.atan2(axis_x[1], axis_x[0]),
        )

    def generalised_force(self, mujoco, data, force, torque=None, point=None):
        """
        Return the generalised force (nv,) of a force (N) at point and a couple (N m) on the body.

        Vectors in the world frame; point None: the contact point T. mj_applyFT after
        mj_kinematics and mj_comPos (which its Jacobian needs), both run by the caller.
        """
        if point is None:
            point = self.contact_point(mujoco, data)
        generalised_force = np.zeros(self.model.nv)
        mujoco.mj_applyFT(
            self.model, data, np.asarray(force, dtype=float),
            np.zeros(3) if torque is None else np.asarray(torque, dtype=float),
            np.asarray(point, dtype=float), self.body, generalised_force)
        return generalised_force


class MujocoWheel:
    """
    MuJoCo model of a rigid wheel disc mounted on a knuckle hinged about a geometry's kingpin.

    Not thread-safe: the instance owns one mjData. mjcf holds the model's MJCF text.
    """

    def __init__(self, geometry, disc_half_thickness=DEFAULT_DISC_HALF_THICKNESS):
        """Build the model of geometry (a KingpinGeometry); disc_half_thickness h in m, > 0."""
        if not (math.isfinite(disc_half_thickness) and disc_half_thickness > 0.0):
            raise ValueError(
                f'disc_half_thickness must be a finite number > 0 m, got {disc_half_thickness!r}')
        self._mujoco = _import_mujoco()
        radius = geometry.wheel_radius
        plane_height, max_distance = _ground_placement((geometry,))

        def mjcf(ground_height):
            return f"""<mujoco model="steered_wheel">
  <compiler angle="radian"/>
  <worldbody>
    <geom name="ground" type="plane" size="0 0 1" pos="{_xml_floats(0, 0, plane_height)}"/>
    <body name="knuckle">
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <joint name="kingpin" type="hinge" pos="{_xml_floats(
                geometry.kingpin_offset_x, geometry.kingpin_offset_y, ground_height)}"
             axis="{_xml_floats(*geometry.kingpin_axis)}"/>{_mounted_wheel(
                '', geometry, disc_half_thickness)}
    </body>
  </worldbody>
</mujoco>
"""
        (ground_height,) = _zero_steer_ground_heights(self._mujoco, mjcf(0.0), [''],
                                                      max_distance)
        self.mjcf = mjcf(ground_height)
        self._model = self._mujoco.MjModel.from_xml_string(self.mjcf)
        self._data = self._mujoco.MjData(self._model)
        self._wheel = _WheelBody(self._model, 'wheel', 'disc', radius, max_distance,
                                 ground_height)
        self._hinge_dof = self._model.joint('kingpin').dofadr[0]

    def _steer(self, delta):
        """Pose the wheel at delta (rad, finite) with mj_kinematics."""
        delta = float(delta)
        if not math.isfinite(delta):
            raise ValueError(f'delta must be finite, got {delta!r}')
        self._data.qpos[0] = delta
        self._mujoco.mj_kinematics(self._model, self._data)

    def solve(self, delta):
        """Return the MujocoWheelState for the steering angle delta (rad, finite float)."""
        self._steer(delta)
        return self._wheel.state(self._mujoco, self._data)

    def solve_many(self, deltas):
        """Return the MujocoWheelState of an array of steering angles (rad), fields stacked."""
        deltas = np.asarray(deltas, dtype=float)
        fields = {name: np.empty(deltas.shape + shape) for name, shape in _FIELD_SHAPES.items()}
        for index in np.ndindex(deltas.shape):
            for name, value in self.solve(deltas[index])._asdict().items():
                fields[name][index] = value
        return MujocoWheelState(**fields)

    def kingpin_moment(self, delta, force, torque=None, point=None):
        """
        Return MuJoCo's generalised force on the kingpin hinge, N m, of a wrench on the wheel.

        The wheel is steered by delta (rad, finite); force F (N, in C) acts at point (m, in C,
        taken as a point of the wheel body; None: MuJoCo's contact point T at delta), together
        with the couple torque (N m, in C; None: no couple). Positive right-handed about the
        hinge axis u, i.e. towards positive delta. Computed by mj_applyFT after mj_kinematics
        and mj_comPos.
        """
        self._steer(delta)
        self._mujoco.mj_comPos(self._model, self._data)
        return float(self._wheel.generalised_force(self._mujoco, self._data, force, torque,
                                                   point)[self._hinge_dof])

    def kingpin_moment_many(self, deltas, forces, torques=None, points=None):
        """
        Return kingpin_moment() over an array of steering angles (rad), in an array of its shape.

        forces, torques and points (N, N m, m, in C; None as in kingpin_moment) broadcast to
        the shape of deltas followed by (3,).
        """
        deltas = np.asarray(deltas, dtype=float)
        vector_shape = deltas.shape + (3,)
        forces = np.broadcast_to(np.asarray(forces, dtype=float), vector_shape)
        torques = None if torques is None else np.broadcast_to(
            np.asarray(torques, dtype=float), vector_shape)
        points = None if points is None else np.broadcast_to(
            np.asarray(points, dtype=float), vector_shape)
        moments = np.empty(deltas.shape)
        for index in np.ndindex(deltas.shape):
            moments[index] = self.kingpin_moment(
                deltas[index], forces[index], None if torques is None else torques[index],
                None if points is None else points[index])
        return moments


class MujocoAxleState(NamedTuple):
    """
    State of the steered axle according to MuJoCo; vectors in A, m; angles in rad.

    Floats and MujocoWheelStates for one steering-wheel angle; MujocoAxle.solve_many stacks each
    into arrays of the angles' shape. NaN throughout beyond the linkage's reach.
    """

    steering_wheel_angle: object
    """theta, rad: positive turns left."""
    rack_travel: object
    """r, m: the rack slide's qpos, along y_A; NaN for the ackermann linkage."""
    steering_angles: tuple
    """(delta_L, delta_R), rad: the two kingpin hinges' qpos."""
    steering_rates: tuple
    """(d(delta_L)/d(theta), d(delta_R)/d(theta)): from the sites' Jacobians (rack) or the
    knuckles' (ackermann)."""
    tie_rod_residuals: tuple
    """(|K_L - J_L| - l_L, |K_R - J_R| - l_R), m, of the sites; NaN for the ackermann linkage."""
    road_wheel_angles: tuple
    """(psi_L, psi_R), rad: the heading of each knuckle's x axis, atan2(xmat_yx, xmat_xx): the
    linkage's (each wheel's own, static toe included, is in wheels)."""
    wheels: tuple
    """(left, right) MujocoWheelState, in A."""
    body_lift: object
    """(h_L + h_R) / 2, m, of MuJoCo's jacking heights."""
    body_roll: object
    """atan2(h_L - h_R, y_L - y_R), rad, y_i the y of each knuckle's origin."""
    kingpin_moments: tuple
    """(M_L, M_R), N m: the generalised force on each hinge of its vertical load at its T."""
    fixed_contact_moments: tuple
    """(M_L, M_R), N m: the same with each load at T0 = W - R_w k, carried with the wheel."""
    steering_wheel_torque: object
    """Q = M_L d(delta_L)/d(theta) + M_R d(delta_R)/d(theta), N m, positive turns left."""
    fixed_contact_torque: object
    """Q of fixed_contact_moments, N m."""


def _bisect(function, low, high):
    """
    Return where function changes sign between low and high (floats, low < high), to the bit.

    function(low) and function(high) must not have the same strict sign. Bisection until the
    midpoint is one of the ends; then the end of the smaller abs(function).
    """
    low_value, high_value = function(low), function(high)
    if low_value == 0.0 or high_value == 0.0:
        return low if low_value == 0.0 else high
    low_positive = low_value > 0.0
    while True:
        middle = 0.5 * (low + high)
        if not low < middle < high:
            return low if abs(low_value) <= abs(high_value) else high
        value = function(middle)
        if value == 0.0:
            return middle
        if (value > 0.0) == low_positive:
            low, low_value = middle, value
        else:
            high, high_value = middle, value


class MujocoAxle:
    """
    MuJoCo model of a steered axle (axle.AxleGeometry): two knuckles, a rack and its tie rods.

    The world frame is A. Each knuckle is a body at the origin of its wheel's C_i (so its frame
    is C_i at delta_i = 0), hinged about the kingpin unit vector u_i through P_i (at MuJoCo's own
    zero-steer ground height, as MujocoWheel) and carrying the wheel as mounted of MujocoWheel
    (frame W_i) and a site at the steering-arm ball joint K_i. The rack is a body on a slide
    along y_A with a site at each rack-end ball joint J_i. MuJoCo gives the poses
    (mj_kinematics), the contact points (mj_geomDistance), the Jacobians (mj_jacSite,
    mj_jacBody) and the generalised forces (mj_applyFT); the linkage's constraint is solved
    here by bisection, not by the core's closed forms:

    * rack: r = +-rack_gain theta, the sign for which the sum of the two road-wheel angles'
      rates (heading of x_w, from the knuckles' rotational Jacobians and the sites' Jacobians)
      is positive at centre. delta_i is the root of f(delta) = |K_i(delta) - J_i(r)| - l_i,
      l_i the sites' distance at centre. A point on a hinge circle has one nearest and one
      farthest point of view from J_i per turn, so f has one minimum and one maximum: both are
      found to the bit by bisection on the sign of its slope (K - J) . dK/d(delta) between
      24 samples of a turn, then delta_i by bisection of f on the flank that carries delta = 0
      at r = 0 (the side of the sign of f's slope there); beyond the reach f does not change
      sign on that flank: NaN. d(delta_i)/dr = -(dg/dr) / (dg/d(delta_i)) of g = |K - J|^2,
      its partial derivatives from the two sites' Jacobians.
    * ackermann: psi_b = theta / steering_ratio, cot(psi_L) = cot(psi_b) - k and cot(psi_R) =
      cot(psi_b) + k, and delta_i the root of heading(delta) - psi_i on the branch through 0,
      found by walking from delta = 0 in steps of 5 deg and bisection; where the heading turns
      back before psi_i (its rate, from the rotational Jacobian, changes sign): NaN.
      d(delta_i)/d(theta) = d(psi_i)/d(theta) / d(psi_i)/d(delta_i), d(psi_i)/d(theta) =
      sin^2(psi_i) / (steering_ratio sin^2(psi_b)).

    With delta_L, delta_R (and r) set, each wheel's MujocoWheelState is read as MujocoWheel
    does, and the kingpin moment of each wheel's vertical load is the generalised force on its
    hinge. Not thread-safe: the instance owns one mjData. mjcf holds the model's MJCF text.
    """

    SAMPLES = 24
    """Samples of a turn of each knuckle between which the extremes of f are bracketed."""
    WALK_STEP = math.radians(5.0)
    """rad: the step of the ackermann linkage's walk along the heading's branch."""

    def __init__(self, axle, disc_half_thickness=DEFAULT_DISC_HALF_THICKNESS):
        """Build the model of axle (an axle.AxleGeometry); disc_half_thickness h in m, > 0."""
        if not (math.isfinite(disc_half_thickness) and disc_half_thickness > 0.0):
            raise ValueError(
                f'disc_half_thickness must be a finite number > 0 m, got {disc_half_thickness!r}')
        self._mujoco = mujoco = _import_mujoco()
        self.axle = axle
        sides = axle.sides
        radius = axle.wheel_radius
        plane_height, max_distance = _ground_placement([side.kingpin for side in sides])
        plane_height += min(side.origin[2] for side in sides)
        rack_sites = ''.join(
            f'\n      <site name="{side.name}_inner" pos="{_xml_floats(*side.tie_rod_inner)}"/>'
            for side in sides)

        def mjcf(ground_heights):
            knuckles = ''.join(f"""
    <body name="{side.name}_knuckle" pos="{_xml_floats(*side.origin)}">
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <joint name="{side.name}_kingpin" type="hinge"
             pos="{_xml_floats(side.kingpin.kingpin_offset_x, side.kingpin.kingpin_offset_y,
                               ground_height - side.origin[2])}"
             axis="{_xml_floats(*side.kingpin_axis)}"/>{_mounted_wheel(
                f'{side.name}_', side.kingpin, disc_half_thickness)}
      <site name="{side.name}_outer" pos="{_xml_floats(
                *(outer - origin for outer, origin in zip(side.tie_rod_outer, side.origin)))}"/>
    </body>""" for side, ground_height in zip(sides, ground_heights))
            return f"""<mujoco model="steered_axle">
  <compiler angle="radian"/>
  <worldbody>
    <geom name="ground" type="plane" size="0 0 1" pos="{_xml_floats(0, 0, plane_height)}"/>
    <body name="rack">
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <joint name="rack" type="slide" axis="0 1 0"/>{rack_sites}
    </body>{knuckles}
  </worldbody>
</mujoco>
"""
        ground_heights = _zero_steer_ground_heights(
            mujoco, mjcf([side.origin[2] for side in sides]),
            [f'{side.name}_' for side in sides], max_distance)
        self.mjcf = mjcf(ground_heights)
        model = self._model = mujoco.MjModel.from_xml_string(self.mjcf)
        self._data = mujoco.MjData(model)
        self._rack_qpos = model.joint('rack').qposadr[0]
        self._rack_dof = model.joint('rack').dofadr[0]
        self._wheels = [_WheelBody(model, f'{side.name}_wheel', f'{side.name}_disc', radius,
                                   max_distance, ground_height)
                        for side, ground_height in zip(sides, ground_heights)]
        self._knuckles = [model.body(f'{side.name}_knuckle').id for side in sides]
        self._hinge_qpos = [model.joint(f'{side.name}_kingpin').qposadr[0] for side in sides]
        self._hinge_dofs = [model.joint(f'{side.name}_kingpin').dofadr[0] for side in sides]
        self._outer_sites = [model.site(f'{side.name}_outer').id for side in sides]
        self._inner_sites = [model.site(f'{side.name}_inner').id for side in sides]
        self._pose(0.0, (0.0, 0.0))
        self._tie_rod_lengths = [float(np.linalg.norm(self._tie_rod_vector(index)))
                                 for index in range(2)]
        if axle.linkage == 'rack':
            # The flank of f that carries delta = 0 at r = 0: the sign of f's slope there.
            self._flanks = [math.copysign(1.0, self._tie_rod_slope(index, 0.0))
                            for index in range(2)]
            self._pose(0.0, (0.0, 0.0), jacobians=True)
            turn = sum(self._heading_rate(index) * self._tie_rod_rate(index)
                       for index in range(2))
            self.rack_rate = math.copysign(axle.rack_gain, turn)
        else:
            self.rack_rate = math.nan

    def _pose(self, rack_travel, deltas, jacobians=False):
        """Set the rack travel (m) and the two hinges (rad); mj_kinematics (and mj_comPos)."""
        data = self._data
        data.qpos[self._rack_qpos] = rack_travel
        for address, delta in zip(self._hinge_qpos, deltas):
            data.qpos[address] = delta
        self._mujoco.mj_kinematics(self._model, data)
        if jacobians:
            self._mujoco.mj_comPos(self._model, data)

    def _steer(self, index, delta, jacobians=False):
        """Set hinge index to delta (rad), keeping the rest; mj_kinematics (and mj_comPos)."""
        self._data.qpos[self._hinge_qpos[index]] = delta
        self._mujoco.mj_kinematics(self._model, self._data)
        if jacobians:
            self._mujoco.mj_comPos(self._model, self._data)

    def _tie_rod_vector(self, index):
        """Return K_i - J_i, m, in A, of the current pose: the sites' positions."""
        site_xpos = self._data.site_xpos
        return site_xpos[self._outer_sites[index]] - site_xpos[self._inner_sites[index]]

    def _site_jacobian(self, site):
        """Return the (3, nv) translational Jacobian of a site (after mj_comPos)."""
        jacobian = np.zeros((3, self._model.nv))
        self._mujoco.mj_jacSite(self._model, self._data, jacobian, None, site)
        return jacobian

    def _tie_rod_error(self, index, delta):
        """Return f(delta) = |K_i(delta) - J_i| - l_i, m, at the current rack travel."""
        self._steer(index, delta)
        return float(np.linalg.norm(self._tie_rod_vector(index))) - self._tie_rod_lengths[index]

    def _tie_rod_slope(self, index, delta):
        """Return (K_i - J_i) . dK_i/d(delta_i), m^2/rad: the sign of f's slope at delta."""
        self._steer(index, delta, jacobians=True)
        return float(self._tie_rod_vector(index)
                     @ self._site_jacobian(self._outer_sites[index])[:, self._hinge_dofs[index]])

    def _tie_rod_rate(self, index):
        """Return d(delta_i)/dr of the current pose (after mj_comPos): -(dg/dr) / (dg/d(delta))."""
        gradient = self._tie_rod_vector(index) @ (
            self._site_jacobian(self._outer_sites[index])
            - self._site_jacobian(self._inner_sites[index]))
        return float(-gradient[self._rack_dof] / gradient[self._hinge_dofs[index]])

    def _heading(self, index):
        """Return psi_i, rad: the heading of knuckle index's x axis, of the current pose."""
        rotation = self._data.xmat[self._knuckles[index]]
        return math.atan2(rotation[3], rotation[0])

    def _heading_rate(self, index):
        """Return d(psi_i)/d(delta_i) of the current pose (after mj_comPos): mj_jacBody."""
        jacobian = np.zeros((3, self._model.nv))
        self._mujoco.mj_jacBody(self._model, self._data, None, jacobian,
                                self._knuckles[index])
        spin = jacobian[:, self._hinge_dofs[index]]
        axis_x = self._data.xmat[self._knuckles[index]].reshape(3, 3)[:, 0]
        rate = np.cross(spin, axis_x)
        return float((axis_x[0] * rate[1] - axis_x[1] * rate[0])
                     / (axis_x[0] ** 2 + axis_x[1] ** 2))

    def _heading_rate_at(self, index, delta):
        """Return d(psi_i)/d(delta_i) with hinge index set to delta (rad)."""
        self._steer(index, delta, jacobians=True)
        return self._heading_rate(index)

    def _rack_steering_angle(self, index, near):
        """
        Return delta_i, rad, at the current rack travel: the root on the flank through 0.

        NaN beyond the reach; of its 2 pi multiples the one nearest near (rad).
        """
        samples = near + 2.0 * math.pi * np.arange(self.SAMPLES) / self.SAMPLES
        values = [self._tie_rod_error(index, float(delta)) for delta in samples]
        step = samples[1] - samples[0]

        def extreme(sample, sign):
            # The extreme lies within a step of the extreme sample: f's slope changes sign there.
            delta = float(samples[sample])
            return _bisect(lambda angle: sign * self._tie_rod_slope(index, angle),
                           delta - step, delta + step)

        highest = extreme(int(np.argmax(values)), 1.0)
        lowest = extreme(int(np.argmin(values)), -1.0)
        flank = self._flanks[index]
        start, end = (lowest, highest) if flank > 0.0 else (highest, lowest)
        end += 2.0 * math.pi * math.ceil((start - end) / (2.0 * math.pi))
        if end == start:
            end += 2.0 * math.pi
        if not (flank * self._tie_rod_error(index, start) <= 0.0
                <= flank * self._tie_rod_error(index, end)):
            return math.nan
        delta = _bisect(lambda angle: self._tie_rod_error(index, angle), start, end)
        return delta - 2.0 * math.pi * round((delta - near) / (2.0 * math.pi))

    def _ackermann_steering_angle(self, index, target):
        """Return delta_i, rad, whose heading is target (rad) on the branch through 0; or NaN."""
        if target == 0.0:
            return 0.0
        heading_sign = math.copysign(1.0, target)
        # The heading rises (or falls) with delta along the branch as it does at delta = 0.
        branch_sign = math.copysign(1.0, self._heading_rate_at(index, 0.0))
        direction = heading_sign * branch_sign

        def passed(delta):
            # How far the heading at delta is past the target along the walk, rad.
            self._steer(index, delta)
            return heading_sign * math.remainder(self._heading(index) - target, 2.0 * math.pi)

        previous = 0.0
        while abs(previous) < 2.0 * math.pi:
            delta = previous + direction * self.WALK_STEP
            if branch_sign * self._heading_rate_at(index, delta) <= 0.0:
                # The heading turned back within this step: up to its turning point only.
                delta = _bisect(lambda angle: self._heading_rate_at(index, angle),
                                *sorted((previous, delta)))
                if passed(delta) < 0.0:
                    return math.nan
            if passed(delta) >= 0.0:
                return _bisect(passed, *sorted((previous, delta)))
            previous = delta
        return math.nan

    def _linkage(self, theta, near):
        """Return (r, (delta_L, delta_R), (d(delta_i)/d(theta)), poses set), NaN beyond reach."""
        axle = self.axle
        if axle.linkage == 'rack':
            rack_travel = self.rack_rate * theta
            self._pose(rack_travel, near)
            deltas = tuple(self._rack_steering_angle(index, near[index]) for index in range(2))
            if math.isnan(sum(deltas)):
                return rack_travel, (math.nan,) * 2, (math.nan,) * 2
            self._pose(rack_travel, deltas, jacobians=True)
            return rack_travel, deltas, tuple(self.rack_rate * self._tie_rod_rate(index)
                                              for index in range(2))
        psi_b = theta / axle.steering_ratio
        shifts = (-axle.ackermann_shift, axle.ackermann_shift)
        # cot(psi_i) = cot(psi_b) + shift, psi_i on the side of psi_b.
        targets = [math.atan2(math.sin(psi_b), math.cos(psi_b) + shift * math.sin(psi_b))
                   for shift in shifts]
        self._pose(0.0, (0.0, 0.0))
        deltas = tuple(self._ackermann_steering_angle(index, target)
                       for index, target in enumerate(targets))
        if math.isnan(sum(deltas)):
            return math.nan, (math.nan,) * 2, (math.nan,) * 2
        self._pose(0.0, deltas, jacobians=True)
        gains = [math.sin(target) ** 2 / math.sin(psi_b) ** 2 if psi_b != 0.0 else 1.0
                 for target in targets]
        return math.nan, deltas, tuple(gain / (axle.steering_ratio * self._heading_rate(index))
                                       for index, gain in enumerate(gains))

    def solve(self, theta, vertical_loads, near=(0.0, 0.0)):
        """
        Return the MujocoAxleState at steering-wheel angle theta (rad, finite float).

        vertical_loads: (F_zL, F_zR), N, the ground's vertical force on each tyre (upwards
        positive), whose kingpin moments and steering-wheel torque the state carries. near:
        the (delta_L, delta_R) of the rack linkage's roots, of whose 2 pi multiples the nearest
        is taken (rad; MujocoAxle.solve_many passes its previous angle: continuation).
        """
        theta = float(theta)
        if not math.isfinite(theta):
            raise ValueError(f'theta must be finite, got {theta!r}')
        rack_travel, deltas, rates = self._linkage(theta, near)
        if math.isnan(sum(deltas)):
            return self._unreachable(theta)
        mujoco, data, axle = self._mujoco, self._data, self.axle
        residuals = tuple(
            float(np.linalg.norm(self._tie_rod_vector(index))) - self._tie_rod_lengths[index]
            if axle.linkage == 'rack' else math.nan for index in range(2))
        wheels = tuple(wheel.state(mujoco, data) for wheel in self._wheels)
        moments, fixed_moments = (tuple(
            float(body.generalised_force(mujoco, data, (0.0, 0.0, load), point=point(wheel))[dof])
            for body, wheel, load, dof in zip(self._wheels, wheels, vertical_loads,
                                              self._hinge_dofs))
            for point in (lambda wheel: wheel.contact_point,
                          lambda wheel: wheel.original_contact_point))
        height_left, height_right = (wheel.jacking_height for wheel in wheels)
        return MujocoAxleState(
            steering_wheel_angle=theta,
            rack_travel=float(rack_travel),
            steering_angles=deltas,
            steering_rates=rates,
            tie_rod_residuals=residuals,
            road_wheel_angles=tuple(self._heading(index) for index in range(2)),
            wheels=wheels,
            body_lift=0.5 * (height_left + height_right),
            body_roll=math.atan2(height_left - height_right,
                                 axle.left.origin[1] - axle.right.origin[1]),
            kingpin_moments=moments,
            fixed_contact_moments=fixed_moments,
            steering_wheel_torque=moments[0] * rates[0] + moments[1] * rates[1],
            fixed_contact_torque=fixed_moments[0] * rates[0] + fixed_moments[1] * rates[1],
        )

    def _unreachable(self, theta):
        """Return the MujocoAxleState beyond the reach: NaN but theta."""
        nan_pair = (math.nan, math.nan)
        wheel = MujocoWheelState(**{name: np.full(shape, math.nan) if shape else math.nan
                                    for name, shape in _FIELD_SHAPES.items()})
        return MujocoAxleState(theta, math.nan, nan_pair, nan_pair, nan_pair, nan_pair,
                               (wheel, wheel), math.nan, math.nan, nan_pair, nan_pair, math.nan,
                               math.nan)

    def solve_many(self, thetas, vertical_loads):
        """
        Return the MujocoAxleState of an array of steering-wheel angles (rad), fields stacked.

        The angles are solved outwards from 0 in order of size, each rack root nearest the
        previous one (continuation along the branch through delta = 0).
        """
        thetas = np.asarray(thetas, dtype=float)
        flat = thetas.reshape(-1)
        states = [None] * flat.size
        order = np.argsort(flat, kind='stable')
        upwards = order[flat[order] >= 0.0]
        downwards = order[flat[order] < 0.0][::-1]
        for indices in (upwards, downwards):
            near = (0.0, 0.0)
            for index in indices:
                states[index] = state = self.solve(flat[index], vertical_loads, near)
                if not math.isnan(sum(state.steering_angles)):
                    near = state.steering_angles
        return _stack(states or [self._unreachable(0.0)], thetas.shape, bool(states))

    def tie_rod_residuals(self, rack_travel, deltas):
        """
        Return (|K_L - J_L| - l_L, |K_R - J_R| - l_R), m: the sites' tie rods at a given pose.

        rack_travel r (m) and deltas (delta_L, delta_R) (rad), floats, e.g. another model's
        solution, set on the rack slide and the hinges (rack linkage).
        """
        self._pose(rack_travel, deltas)
        return tuple(float(np.linalg.norm(self._tie_rod_vector(index)))
                     - self._tie_rod_lengths[index] for index in range(2))


def _stack(states, shape, filled):
    """Stack equal-structured states (NamedTuples, tuples, floats, arrays) into arrays of shape."""
    first = states[0]
    if isinstance(first, tuple):
        parts = [_stack([state[field] for state in states], shape, filled)
                 for field in range(len(first))]
        return type(first)(*parts) if hasattr(first, '_fields') else tuple(parts)
    values = np.array(states, dtype=float) if filled else np.empty((0,) + np.shape(first))
    return values.reshape(shape + np.shape(first))


def generated_axle(rng, linkage='rack'):
    """
    Return a random axle.AxleGeometry of a plausible car, drawn from rng (a numpy Generator).

    Track, wheelbase, wheel radius, each wheel's caster, lean and kingpin offsets, the rack
    ahead of or behind the axle, each wheel's tie-rod hardpoints, rack gain, steering ratio and
    Ackermann percentage are drawn independently (the two sides are not mirror images); draws
    that AxleGeometry rejects are drawn again. The population over which the validation
    compares the axle's closed forms with MujocoAxle.
    """
    from .axle import AxleGeometry, AxleSide
    from .kinematics import KingpinGeometry

    while True:
        track, wheelbase = rng.uniform(1.2, 2.0), rng.uniform(2.0, 3.5)
        radius = rng.uniform(0.25, 0.4)
        arm_sign = rng.choice((-1.0, 1.0))      # the rack behind (-1) or ahead of the axle
        sides = []
        for name, y_sign in (('left', 1.0), ('right', -1.0)):
            outer = (arm_sign * rng.uniform(0.08, 0.2), y_sign * (0.5 * track - rng.uniform(
                0.05, 0.2)), rng.uniform(-0.15, 0.1))
            inner = (outer[0] + rng.uniform(-0.04, 0.04),
                     outer[1] - y_sign * rng.uniform(0.15, 0.4),
                     outer[2] + rng.uniform(-0.05, 0.05))
            kingpin = KingpinGeometry(
                math.radians(rng.uniform(-20.0, 10.0)), y_sign * math.radians(rng.uniform(
                    -5.0, 20.0)), rng.uniform(-0.05, 0.08), y_sign * rng.uniform(-0.08, 0.06),
                radius)
            sides.append(AxleSide(name, kingpin, (0.0, y_sign * 0.5 * track, 0.0), inner, outer))
        try:
            return AxleGeometry(*sides, track=track, wheelbase=wheelbase, linkage=linkage,
                                rack_gain=rng.uniform(0.005, 0.012),
                                steering_ratio=rng.uniform(10.0, 20.0),
                                ackermann_percentage=rng.uniform(-50.0, 150.0))
        except ValueError:
            continue


def mounted_axle(axle, rng, move_origins=False):
    """
    Return axle with each wheel mounted at random, drawn from rng (a numpy Generator).

    Static camber uniform within +-5 deg and static toe within +-3 deg, drawn for each wheel
    independently; move_origins: each C_i's origin also moved off its place by up to 2 cm along
    each axis (the knuckle, the kingpin and the wheel with it; the tie rods stay in A).
    """
    def mounted(side):
        kingpin = replace(side.kingpin, static_camber=math.radians(rng.uniform(-5.0, 5.0)),
                          static_toe=math.radians(rng.uniform(-3.0, 3.0)))
        origin = (np.array(side.origin) + rng.uniform(-0.02, 0.02, 3) if move_origins
                  else side.origin)
        return replace(side, kingpin=kingpin, origin=tuple(float(c) for c in origin))
    return replace(axle, left=mounted(axle.left), right=mounted(axle.right))
