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

The MuJoCo world frame is C. The wheel is a body hinged about the kingpin unit vector u through
P = (s_a, s_b, -R_w); its body frame is W, so it coincides with C at delta = 0. The wheel disc
is a flat ellipsoid with semi-axes (R_w, h, R_w), h = 1e-8 m by default, and the ground is a
plane parallel to z_c = -R_w but placed far enough below that it never touches the disc.

For a steering angle delta the reference sets qpos = delta, runs mj_kinematics and reads

* the wheel pose from the body's xpos (wheel centre W) and xmat (rotation W -> C),
* the contact point T as the point of the disc nearest the ground, from mj_geomDistance,
* camber gamma = asin(j_z), j the spin axis y_w (second column of xmat),
* the original contact point T0 = W - R_w k, the rim point below W at delta = 0, carried with
  the wheel (k the third column of xmat),
* contact drift beta, the signed angle in the wheel plane from T0 to T, positive towards +x_w,
* jacking height h = -R_w - z_T, how far the body must rise for T to stay on the ground.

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
    """h, m: -R_w - z_T, the rise of the body that keeps T on the ground; positive: it rises."""


_FIELD_SHAPES = {'wheel_center': (3,), 'rotation': (3, 3), 'camber': (), 'contact_point': (3,),
                 'contact_drift': (), 'original_contact_point': (3,), 'jacking_height': ()}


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


class MujocoWheel:
    """
    MuJoCo model of a rigid wheel disc hinged about the kingpin of a KingpinGeometry.

    Not thread-safe: the instance owns one mjData. mjcf holds the model's MJCF text.
    """

    def __init__(self, geometry, disc_half_thickness=DEFAULT_DISC_HALF_THICKNESS):
        """Build the model of geometry (a KingpinGeometry); disc_half_thickness h in m, > 0."""
        if not (math.isfinite(disc_half_thickness) and disc_half_thickness > 0.0):
            raise ValueError(
                f'disc_half_thickness must be a finite number > 0 m, got {disc_half_thickness!r}')
        self._mujoco = _import_mujoco()
        radius = geometry.wheel_radius
        # Every disc point lies within |P| + R_w of P, and rotating about the axis through P
        # keeps it there: the disc stays above z = P_z - |P| - R_w. The ground goes 1 m lower.
        reach = math.hypot(*geometry.ground_point) + radius
        ground_height = -radius - reach - 1.0
        self._max_distance = 2.0 * (reach - ground_height)
        self.mjcf = f"""<mujoco model="steered_wheel">
  <worldbody>
    <geom name="ground" type="plane" size="0 0 1" pos="{_xml_floats(0, 0, ground_height)}"/>
    <body name="wheel">
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <joint name="kingpin" type="hinge" pos="{_xml_floats(*geometry.ground_point)}"
             axis="{_xml_floats(*geometry.kingpin_axis)}"/>
      <geom name="disc" type="ellipsoid"
            size="{_xml_floats(radius, disc_half_thickness, radius)}"/>
    </body>
  </worldbody>
</mujoco>
"""
        self._model = self._mujoco.MjModel.from_xml_string(self.mjcf)
        self._data = self._mujoco.MjData(self._model)
        self._wheel_body = self._model.body('wheel').id
        self._hinge_dof = self._model.joint('kingpin').dofadr[0]
        self._disc = self._model.geom('disc').id
        self._ground = self._model.geom('ground').id
        self._radius = radius

    def _steer(self, delta):
        """Pose the wheel at delta (rad, finite) with mj_kinematics."""
        delta = float(delta)
        if not math.isfinite(delta):
            raise ValueError(f'delta must be finite, got {delta!r}')
        self._data.qpos[0] = delta
        self._mujoco.mj_kinematics(self._model, self._data)

    def _contact_point(self):
        """Return T (m, in C) of the current pose: the disc point nearest the ground."""
        fromto = np.zeros(6)
        distance = self._mujoco.mj_geomDistance(
            self._model, self._data, self._disc, self._ground, self._max_distance, fromto)
        if not distance < self._max_distance:
            raise RuntimeError(f'mj_geomDistance found no distance below {self._max_distance} m')
        return fromto[:3].copy()

    def solve(self, delta):
        """Return the MujocoWheelState for the steering angle delta (rad, finite float)."""
        self._steer(delta)
        data = self._data
        wheel_center = data.xpos[self._wheel_body].copy()
        rotation = data.xmat[self._wheel_body].reshape(3, 3).copy()
        contact_point = self._contact_point()
        axis_x, spin_axis, axis_z = rotation.T
        rim_vector = contact_point - wheel_center
        return MujocoWheelState(
            wheel_center=wheel_center,
            rotation=rotation,
            camber=math.asin(min(1.0, max(-1.0, spin_axis[2]))),
            contact_point=contact_point,
            contact_drift=math.atan2(rim_vector @ axis_x, -(rim_vector @ axis_z)),
            original_contact_point=wheel_center - self._radius * axis_z,
            jacking_height=float(-self._radius - contact_point[2]),
        )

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
        mujoco, model, data = self._mujoco, self._model, self._data
        if point is None:
            point = self._contact_point()
        mujoco.mj_comPos(model, data)
        generalised_force = np.zeros(model.nv)
        mujoco.mj_applyFT(
            model, data, np.asarray(force, dtype=float),
            np.zeros(3) if torque is None else np.asarray(torque, dtype=float),
            np.asarray(point, dtype=float), self._wheel_body, generalised_force)
        return float(generalised_force[self._hinge_dof])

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
