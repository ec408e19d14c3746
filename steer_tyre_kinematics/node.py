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
ROS 2 node: the steering angle in, the steered wheel's pose, camber and contact point out.

Input (relative names, so ``-r __ns:=/front_left`` and remapping work):

* ``steering_angle`` (std_msgs/msg/Float64, delta in rad) when ``steering_joint`` is empty,
* else ``joint_states`` (sensor_msgs/msg/JointState): the position of joint ``steering_joint``;
  with ``input_angle`` road_wheel either is the road-wheel angle psi (rad), and the node solves
  delta from it (kinematics.steering_angle_from_road_wheel_angle).
* ``tyre_wrench`` (geometry_msgs/msg/WrenchStamped, optional): the ground's force (N) and couple
  (N m) on the tyre at the contact point, in frame C (header frame_id empty or ``frame_id``), for
  the kingpin moment of the following steering inputs, until it is older than
  ``tyre_wrench_timeout`` s on the node's clock (a jump back of the clock drops a wrench
  received after the new time); else the static load (0, 0, ``vertical_load``).

Geometry: the parameters (caster_angle ... static_toe), or with ``urdf_steering_joint`` set the
vehicle's URDF, from the parameter ``robot_description`` or, while that is empty, the latched
``robot_description`` topic (geometry_source.py): the node then sets the geometry parameters and
frame_id = B itself, publishes every position in the URDF's frame B, reads that joint's own
position in joint_states as delta = joint_sign q, and ignores a delta beyond its limits.

Outputs: one message on each topic of interface.OUTPUTS for every valid input, in frame C
(header frame_id = ``frame_id``), as messages.MESSAGE_TYPES says; with ``tf_child_frame`` set,
also one tf2_msgs/msg/TFMessage on /tf per valid input, stamped as the outputs, of the
transforms frame_id -> tf_child_frame (the wheel pose) and tf_child_frame ->
<tf_child_frame>_contact (the tyre contact frame), as tf_frames.py says. Besides, on timers of
the steady clock (so they run with use_sim_time before any /clock):

* ``markers`` (visualization_msgs/msg/MarkerArray): the wheel, the kingpin, T, T0 and the drift
  arc of the latest state (markers.py), at most ``marker_rate`` Hz and only while subscribed;
* ``/diagnostics`` (diagnostic_msgs/msg/DiagnosticArray): every ``diagnostics_period`` s, the
  status of the steering input (diagnostics.py), after diagnostic_updater's conventions.

Per input the node takes the steering input raw and decodes it itself (wire.py; bytes that are
no message are ignored and counted; so are the tyre wrenches, read best effort), and
publishes the serialised bytes of each output (messages.MESSAGE_TYPES' encoders) on the outputs
that have a subscriber, skipping the others
(/tf is published whenever tf_child_frame is set); it only counts and keeps the latest state,
the timers do the rest. It logs one INFO line at start-up, one per accepted parameter change
(old -> new), one per re-subscription of the input and one per jump back of the node clock,
none per message.

The node spins on rclpy's EventsExecutor unless its read-only parameter ``executor`` says
``single_threaded``: on this rclpy it costs about 40 % less CPU per input (bench/run.py).

All of this but solving an input and the wheel's pieces of the logs, markers and diagnostics is
publishing.SteeringNode's, which the axle node (axle_node.py) shares.
"""

import math
import sys

from .diagnostics import BEYOND_JOINT_LIMITS
from .diagnostics import UNREACHABLE_ANGLE
from .geometry_source import WHEEL_DOOR
from .interface import OUTPUTS
from .interface import QUANTITIES
from .interface import quantity_values
from .interface import STEERING_ANGLE_TOPIC
from .interface import TYRE_WRENCH_TOPIC
from .kinematics import road_wheel_angle_reach
from .kinematics import solve_float
from .kinematics import steering_angle_from_road_wheel_angle
from .marker_messages import fill_marker_array
from .marker_messages import new_marker_array
from .markers import marker_geometry
from .parameters import GEOMETRY_PARAMETERS
from .parameters import SPECS
from .parameters import WHEEL_TABLE
from .publishing import describe_value
from .publishing import describe_wrench
from .publishing import FLOAT64_INPUT
from .publishing import main as run
from .publishing import OutputPublishers
from .publishing import SteeringNode
from .tf_frames import frames_problem
from .tf_frames import wheel_frames
from .tf_frames import wheel_transforms

PROGRAM = 'steer_tyre_node'


class SteerTyreNode(SteeringNode):
    """Solves the steering tyre kinematics for every steering angle it receives."""

    TABLE = WHEEL_TABLE
    URDF_DOOR = WHEEL_DOOR

    def _configure(self, old_values):
        values, urdf = self._values, self._source.urdf
        self._static_force = (0.0, 0.0, values['vertical_load'])
        self._road_wheel_input = values['input_angle'] == 'road_wheel'
        # The URDF steering joint's own position in joint_states is q = joint_sign delta.
        self._input_sign = urdf.joint_sign if urdf is not None and not self._road_wheel_input \
            and values['steering_joint'] == urdf.steering_joint else 1.0
        (self._steering_limits,) = self._source.steering_limits()

    def _create_interfaces(self):
        self._outputs = OutputPublishers(self, OUTPUTS, QUANTITIES)
        self._subscribe_wrench(TYRE_WRENCH_TOPIC)

    def _angle_input(self, values):
        return STEERING_ANGLE_TOPIC, FLOAT64_INPUT

    def _angle_description(self):
        return ('road-wheel angle psi, the heading of the wheel, rad' if self._road_wheel_input
                else 'steering angle delta about the kingpin, rad')

    def _model_description(self):
        geometry = ', '.join(f'{name} {describe_value(SPECS[name], self._values[name])}'
                             for name in GEOMETRY_PARAMETERS)
        return (f'geometry {geometry}; static load '
                f'{describe_value(SPECS["vertical_load"], self._values["vertical_load"])}')

    def _publish(self, angle, sec, nanosec):
        """Solve for the input angle and publish every read output with this header stamp."""
        geometry = self._geometry
        delta = angle * self._input_sign
        if self._road_wheel_input:
            delta = steering_angle_from_road_wheel_angle(geometry, angle)
            if math.isnan(delta):
                self._ignore_unreachable(UNREACHABLE_ANGLE, f'road-wheel angle {angle}',
                                         road_wheel_angle_reach(geometry), 'kingpin')
                return
        low, high = self._steering_limits
        if not low <= delta <= high:
            self._ignore_unreachable(BEYOND_JOINT_LIMITS, f'steering angle {delta}',
                                     self._steering_limits,
                                     f'limits of URDF joint {self._source.urdf.steering_joint!r}')
            return
        state = solve_float(geometry, delta)
        values = quantity_values(geometry, state,
                                 *self._wrench_in_force(TYRE_WRENCH_TOPIC, self._static_force))
        self._accept(geometry, state, sec, nanosec, values)

    def _new_marker_array(self):
        return new_marker_array()

    def _fill_markers(self, latest):
        geometry, state, _ = latest
        fill_marker_array(self._marker_array, *self._marker_stamp(latest),
                          marker_geometry(geometry, state, self._values['wheel_width']))

    def _tf_frames(self, values):
        child = values['tf_child_frame']
        return wheel_frames(values['frame_id'], child) if child else ()

    def _tf_transforms(self, state):
        return wheel_transforms(state)

    def _tf_problem(self, values):
        child = values['tf_child_frame']
        return frames_problem(values['frame_id'], child, 'tf_child_frame') if child else None

    def _status_values(self):
        return ([(f'{name} ({SPECS[name].unit})', repr(self._values[name]))
                 for name in GEOMETRY_PARAMETERS]
                + [('tyre wrench in force', describe_wrench(
                    *self._wrench_in_force(TYRE_WRENCH_TOPIC, self._static_force)))])


def main(args=None):
    """Run the node until SIGINT or SIGTERM (exit 0); unusable arguments or parameters exit 1."""
    return run(args, SteerTyreNode, PROGRAM)


if __name__ == '__main__':
    sys.exit(main())
