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
ROS 2 node of the steered axle: one steering input in, both wheels and the axle's numbers out.

Input (relative names), by parameter ``input``:

* steering_wheel (default): the steering-wheel angle theta (rad, positive left) on
  ``steering_wheel_angle`` (std_msgs/msg/Float64) when ``steering_joint`` is empty;
* bicycle: the bicycle angle psi_b (rad, the stack's single road-wheel angle) on
  ``bicycle_angle_cmd`` (Float64), solved to theta (axle.steering_wheel_angle_from_bicycle_angle);
* ackermann: psi_b as ``drive.steering_angle`` (float32) of an
  ackermann_msgs/msg/AckermannDriveStamped on ``ackermann_cmd``, solved to theta as for bicycle;
  its header stamp is the outputs' when non-zero, else the node clock;
* with ``steering_joint`` set, that joint's position in ``joint_states`` (JointState) is the
  input instead (theta for steering_wheel, else psi_b), stamped as in the wheel node;
* ``left/tyre_wrench``, ``right/tyre_wrench`` (geometry_msgs/msg/WrenchStamped, optional): the
  ground's force and couple on each tyre at its contact point, in frame A (header frame_id empty
  or ``frame_id``), until older than ``tyre_wrench_timeout``; else (0, 0, that wheel's
  ``left.vertical_load`` or ``right.vertical_load``).

Geometry: the parameters, or with ``left.urdf_steering_joint`` and ``right.urdf_steering_joint``
set the vehicle's URDF (robot_description parameter or topic, geometry_source.py): the node then
sets the geometry parameters and frame_id = B itself, publishes every position in B, and its
reach of theta is narrowed to the two joints' limits.

Outputs: one message on each published topic of interface.AXLE_OUTPUTS for every valid input,
in frame A (header frame_id = ``frame_id``): the axle's (steering_wheel_angle, bicycle_angle,
steering_wheel_torque, rack_force, body_lift, body_roll, ackermann_error) and every wheel output
under ``left/`` and ``right/``. ``steering_wheel_angle`` is not advertised while it is the input
topic itself, ``rack_force`` not for the ackermann linkage; a change of ``input``,
``steering_joint`` or ``linkage`` advertises them again. With ``left.tf_child_frame`` or
``right.tf_child_frame`` set, also one tf2_msgs/msg/TFMessage on /tf per valid input, stamped
as the outputs, of that wheel's transforms frame_id -> child frame (the wheel pose in A) and
child frame -> <child frame>_contact (tf_frames.py), of both wheels when both are set.
While the subscribed outputs read nothing but interface.AXLE_STEERING_QUANTITIES (say
steering_wheel_torque alone) and no wheel goes on /tf, an input solves only the linkage and the
two wheels' contact points (interface.axle_steering_values), not the rest of the wheels' states
nor the axle's own angles and heights.
``markers``: both wheels as the wheel node draws them and the rack and tie rods (LINE_LIST);
``/diagnostics``: the status of the steering input with the linkage and its reach. A
steering-wheel or bicycle angle beyond the linkage's reach is ignored, counted, with a
throttled warning giving the reach.

Everything but solving an input and the pieces of the logs, markers and diagnostics that are the
axle's is publishing.SteeringNode's, shared with the wheel node (node.py).
"""

import sys

from visualization_msgs.msg import MarkerArray

from .axle import AxleState
from .axle import reach_within_limits
from .axle import SIDES
from .axle import solve_axle
from .axle import steering_wheel_angle_from_bicycle_angle
from .diagnostics import AXLE_IGNORE_CAUSES
from .diagnostics import UNREACHABLE_BICYCLE_ANGLE
from .diagnostics import UNREACHABLE_STEERING_WHEEL_ANGLE
from .geometry_source import AXLE_DOOR
from .interface import ACKERMANN_CMD_TOPIC
from .interface import AXLE_INPUT_TOPICS
from .interface import AXLE_NODE_NAME
from .interface import AXLE_QUANTITIES
from .interface import axle_quantity_values
from .interface import AXLE_STEERING_QUANTITIES
from .interface import axle_steering_values
from .interface import AXLE_TYRE_WRENCH_TOPICS
from .interface import published_axle_outputs
from .marker_messages import fill_linkage_marker
from .marker_messages import fill_marker_array
from .marker_messages import new_linkage_marker
from .marker_messages import new_marker_array
from .markers import linkage_lines
from .markers import marker_geometry
from .parameters import AXLE_PARAMETERS_OWN
from .parameters import AXLE_TABLE
from .publishing import ACKERMANN_INPUT
from .publishing import describe_value
from .publishing import describe_wrench
from .publishing import FLOAT64_INPUT
from .publishing import main as run
from .publishing import OutputPublishers
from .publishing import SteeringNode
from .tf_frames import wheel_frames
from .tf_frames import wheel_transforms
from .tf_frames import wheels_frames_problem

PROGRAM = 'steer_axle_node'
# Parameter input -> (topic, publishing.AngleInput) of the input without steering_joint.
ANGLE_INPUTS = {choice: (topic, ACKERMANN_INPUT if topic == ACKERMANN_CMD_TOPIC else FLOAT64_INPUT)
                for choice, topic in AXLE_INPUT_TOPICS.items()}


def tf_children(values):
    """Return (parameter name, child frame) of each wheel, left first, that values give TF."""
    names = (f'{side}.tf_child_frame' for side in SIDES)
    return tuple((name, values[name]) for name in names if values[name])


def advertised_outputs(values, linkage):
    """
    Return the rows of interface.AXLE_OUTPUTS the node publishes with these parameter values.

    interface.published_axle_outputs: steering_wheel_angle is the input topic for input
    steering_wheel without a steering_joint.
    """
    return published_axle_outputs(
        values['input'] == 'steering_wheel' and not values['steering_joint'], linkage)


class SteerAxleNode(SteeringNode):
    """Solves the steered axle for every steering input it receives."""

    TABLE = AXLE_TABLE
    URDF_DOOR = AXLE_DOOR
    IGNORED = AXLE_IGNORE_CAUSES

    def _configure(self, old_values):
        values = self._values
        self._static_forces = tuple((0.0, 0.0, values[f'{side}.vertical_load'])
                                    for side in SIDES)
        self._bicycle_input = values['input'] != 'steering_wheel'
        # The wheels (indices into SIDES) whose transforms go on /tf.
        self._tf_wheels = tuple(index for index, side in enumerate(SIDES)
                                if values[f'{side}.tf_child_frame'])
        axle = self._geometry
        if axle is not None:
            # The linkage's reach of theta and of psi_b, within the URDF joints' limits if any.
            self._reach = reach_within_limits(axle, self._source.steering_limits())
            self._bicycle_reach = axle.bicycle_angle_reach if self._reach == axle.reach else \
                tuple(solve_axle(axle, theta).bicycle_angle for theta in self._reach)
            self._reach_owner = f'{axle.linkage} linkage' + (
                '' if self._source.urdf is None else ' within the URDF joint limits')
        if self._outputs is not None:
            outputs = advertised_outputs(values, values['linkage'])
            if outputs != self._outputs.outputs:
                self._outputs.advertise(outputs)

    def _create_interfaces(self):
        self._outputs = OutputPublishers(
            self, advertised_outputs(self._values, self._values['linkage']), AXLE_QUANTITIES)
        for topic in AXLE_TYRE_WRENCH_TOPICS:
            self._subscribe_wrench(topic)

    def _angle_input(self, values):
        return ANGLE_INPUTS[values['input']]

    def _angle_description(self):
        if not self._bicycle_input:
            return 'steering-wheel angle theta, rad'
        angle = 'bicycle angle psi_b, rad, solved to the steering-wheel angle theta'
        if self._values['input'] == 'ackermann' and not self._values['steering_joint']:
            return f'drive.steering_angle, the {angle}'
        return angle

    def _model_description(self):
        geometry = ', '.join(f'{spec.name} {describe_value(spec, self._values[spec.name])}'
                             for spec in AXLE_PARAMETERS_OWN)
        loads = ', '.join(f'{side} {force[2]!r} N'
                          for side, force in zip(SIDES, self._static_forces))
        low, high = self._reach
        return (f'axle {geometry}; reach of theta [{low:.6g}, {high:.6g}] rad; static loads '
                f'{loads}')

    def _publish(self, angle, sec, nanosec):
        """Solve for the input angle and publish every read output with this header stamp."""
        axle = self._geometry
        theta = angle
        low, high = self._reach
        if self._bicycle_input:
            theta = steering_wheel_angle_from_bicycle_angle(axle, angle)
            if not low <= theta <= high:    # NaN beyond the linkage's own reach
                self._ignore_unreachable(UNREACHABLE_BICYCLE_ANGLE, f'bicycle angle {angle}',
                                         self._bicycle_reach, self._reach_owner)
                return
        elif not low <= theta <= high:
            self._ignore_unreachable(UNREACHABLE_STEERING_WHEEL_ANGLE,
                                     f'steering-wheel angle {angle}', self._reach,
                                     self._reach_owner)
            return
        wrenches = tuple(self._wrench_in_force(topic, force)
                         for topic, force in zip(AXLE_TYRE_WRENCH_TOPICS, self._static_forces))
        if self._tf_wheels or not self._outputs.read <= AXLE_STEERING_QUANTITIES:
            state = solve_axle(axle, theta)
            self._accept(axle, state, sec, nanosec, axle_quantity_values(axle, state, wrenches))
        else:
            # Only the steering system is read: the markers solve the rest if they are shown.
            self._accept(axle, theta, sec, nanosec, axle_steering_values(axle, theta, wrenches))

    def _new_marker_array(self):
        self._wheel_marker_arrays = tuple(new_marker_array(f'{AXLE_NODE_NAME}/{side}')
                                          for side in SIDES)
        self._linkage_marker = new_linkage_marker(f'{AXLE_NODE_NAME}/linkage')
        return MarkerArray(markers=[marker for wheel in self._wheel_marker_arrays
                                    for marker in wheel.markers] + [self._linkage_marker])

    def _fill_markers(self, latest):
        axle, state, _ = latest
        if not isinstance(state, AxleState):
            state = solve_axle(axle, state)
        stamp, frame_id = self._marker_stamp(latest)
        for side, wheel, array in zip(axle.sides, state.wheels, self._wheel_marker_arrays):
            fill_marker_array(array, stamp, frame_id,
                              marker_geometry(side, wheel, self._values['wheel_width']))
        fill_linkage_marker(self._linkage_marker, stamp, frame_id,
                            linkage_lines(axle, state), axle.wheel_radius)

    def _tf_frames(self, values):
        return tuple(frame for _, child in tf_children(values)
                     for frame in wheel_frames(values['frame_id'], child))

    def _tf_transforms(self, state):
        return tuple(transform for index in self._tf_wheels
                     for transform in wheel_transforms(state.wheels[index]))

    def _tf_problem(self, values):
        return wheels_frames_problem(values['frame_id'], tf_children(values))

    def _status_values(self):
        axle = self._geometry
        return ([('input', self._values['input']),
                 ('linkage', axle.linkage),
                 ('reach of the steering-wheel angle (rad)', repr(list(self._reach))),
                 ('reach of the bicycle angle (rad)', repr(list(self._bicycle_reach)))]
                + [(f'{spec.name} ({spec.unit})' if spec.unit else spec.name,
                    repr(self._values[spec.name])) for spec in AXLE_PARAMETERS_OWN
                   if spec.name != 'linkage']
                + [(f'{side} tyre wrench in force', describe_wrench(
                    *self._wrench_in_force(topic, force))) for side, topic, force in
                   zip(SIDES, AXLE_TYRE_WRENCH_TOPICS, self._static_forces)])


def main(args=None):
    """Run the node until SIGINT or SIGTERM (exit 0); unusable arguments or parameters exit 1."""
    return run(args, SteerAxleNode, PROGRAM)


if __name__ == '__main__':
    sys.exit(main())
