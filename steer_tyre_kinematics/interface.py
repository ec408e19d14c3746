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
The node's ROS interface: names, message types, QoS depth and the table of its outputs.

OUTPUTS is the one declaration of what the node publishes: per output its topic, message type,
unit, meaning, the quantities that fill it and its columns in the sweep's CSV and tables. The
node's publishers, the bag tool's topics and encoders, the sweep, the demo, the tests, the
benchmark and the documentation's topic tables all come from it. No rclpy: the tools import it too.
"""

import math
from typing import NamedTuple

import numpy as np

from .axle import rack_force
from .axle import SIDES
from .axle import steering_wheel_torque
from .axle import steering_wheel_torque_at
from .kinematics import kingpin_moment_at
from .kinematics import WheelState

NODE_NAME = 'steer_tyre_kinematics'
AXLE_NODE_NAME = 'steer_axle_kinematics'

STEERING_ANGLE_TOPIC = 'steering_angle'
STEERING_ANGLE_TYPE = 'std_msgs/msg/Float64'
JOINT_STATES_TOPIC = 'joint_states'
JOINT_STATES_TYPE = 'sensor_msgs/msg/JointState'
TYRE_WRENCH_TOPIC = 'tyre_wrench'
TYRE_WRENCH_TYPE = 'geometry_msgs/msg/WrenchStamped'
# A car-like stack's steering command; its drive.steering_angle is a road-wheel (bicycle)
# angle. steer_tyre_bag reads it from a bag's --topic.
ACKERMANN_TYPE = 'ackermann_msgs/msg/AckermannDriveStamped'
# The wheel pose and the tyre contact frame as TF (tf_frames.py), published by the node when
# tf_child_frame is set and written by steer_tyre_bag --tf. Absolute: TF is one global tree,
# not under the node's namespace.
TF_TOPIC = '/tf'
TF_TYPE = 'tf2_msgs/msg/TFMessage'

# The vehicle's URDF as robot_state_publisher publishes it: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST
# of this depth, so a node that subscribes later gets the latest. Read by the nodes whose
# geometry comes from a URDF while their parameter robot_description is empty.
ROBOT_DESCRIPTION_TOPIC = 'robot_description'
ROBOT_DESCRIPTION_TYPE = 'std_msgs/msg/String'
ROBOT_DESCRIPTION_QOS_DEPTH = 1

FLOAT64 = 'std_msgs/msg/Float64'
POINT_STAMPED = 'geometry_msgs/msg/PointStamped'
POSE_STAMPED = 'geometry_msgs/msg/PoseStamped'

# What fills the outputs: the fields of kinematics.WheelState, then those computed beside it.
QUANTITIES = WheelState._fields + ('kingpin_moment',)

# The inputs' KEEP_LAST history (reliability: parameter input_qos), 1 s at 1 kHz: the inputs
# of a burst that the node takes slower than they come (a sender catching up after a stall, a
# bag played fast) wait instead of being dropped. A sender's 333 ms pause at 1 kHz lost 215 to
# 231 of the axle node's inputs with 100, none with 1000 (doc/performance.md). Under a
# sustained overload the outputs then lag by up to this many inputs.
INPUT_QOS_DEPTH = 1000
# Outputs are RELIABLE and VOLATILE with a KEEP_LAST history as deep as the inputs': the node
# answers the inputs waiting in its input history faster than a reader acknowledges them, and a
# writer's KEEP_LAST history overwrites samples that a reliable reader has not yet received
# (with 100, a burst of 400 inputs lost 9 to 61 of them on a machine 2.5 times faster than this
# one). Fast DDS drops a sample from a VOLATILE writer's history once every reader has
# acknowledged it, so the history holds only the samples in flight (doc/performance.md: the
# memory and CPU this costs).
OUTPUT_QOS_DEPTH = INPUT_QOS_DEPTH
# /tf, per input as the outputs, with their depth and the reliability and durability of tf2_ros's
# TransformBroadcaster (DynamicBroadcasterQoS: RELIABLE, VOLATILE, KEEP_LAST 100). Depth is no
# part of QoS matching, so every TF listener matches it as a broadcaster's; ros2 bag record
# keeps it as the /tf topic's offered QoS.
TF_QOS_DEPTH = OUTPUT_QOS_DEPTH

# Not per input: RViz markers of the latest state, at most marker_rate Hz while subscribed, and
# the status of the steering input every diagnostics_period s on diagnostic_updater's absolute
# topic. Both RELIABLE, VOLATILE, KEEP_LAST 1, as diagnostic_updater publishes: only the latest
# matters.
MARKERS_TOPIC = 'markers'
MARKERS_TYPE = 'visualization_msgs/msg/MarkerArray'
DIAGNOSTICS_TOPIC = '/diagnostics'
DIAGNOSTICS_TYPE = 'diagnostic_msgs/msg/DiagnosticArray'
DIAGNOSTICS_TASK = 'steering input'
LATEST_QOS_DEPTH = 1

DEGREES = 180.0 / math.pi
MILLIMETRES = 1e3


class Column(NamedTuple):
    """One number of an output in the sweep's CSV (SI unit) and readable tables."""

    csv: str
    """CSV header, named with its SI unit: 'camber_rad'."""
    title: str = ''
    """Header in the readable tables of steer_tyre_sweep and steer_tyre_demo; '' = not shown."""
    scale: float = 1.0
    """Factor from the SI value to the readable table's unit."""


class Output(NamedTuple):
    """One output topic of the node, published once for every valid steering input."""

    topic: str
    """Relative topic name."""
    msgtype: str
    """ROS 2 message type, 'std_msgs/msg/Float64'."""
    quantities: tuple
    """Names in QUANTITIES that fill the message, in its field order."""
    unit: str
    """Unit of the content, as the documentation's topic tables show it."""
    meaning: str
    """What the content is, with its paper symbol and sign, as the topic tables show it."""
    columns: tuple
    """One Column per number of the content, in message order."""
    published: bool = True
    """False: a column of the sweep only, not a topic (a number that is often undefined)."""


OUTPUTS = (
    Output('camber', FLOAT64, ('camber',), 'rad',
           'camber γ (static camber included), positive when the top of the wheel leans '
           'towards −y',
           (Column('camber_rad', 'camber[deg]', DEGREES),)),
    Output('contact_drift', FLOAT64, ('contact_drift',), 'rad',
           'contact drift β along the rim from T0 to T, positive towards +x_w',
           (Column('contact_drift_rad', 'drift[deg]', DEGREES),)),
    Output('wheel_pose', POSE_STAMPED, ('wheel_center', 'quaternion'), 'm, quaternion',
           'wheel centre W and orientation of W in C (x, y, z, w), w ≥ 0',
           (Column('wheel_x_m', 'wheel_x[mm]', MILLIMETRES),
            Column('wheel_y_m', 'wheel_y[mm]', MILLIMETRES),
            Column('wheel_z_m', 'wheel_z[mm]', MILLIMETRES),
            Column('qx'), Column('qy'), Column('qz'), Column('qw'))),
    Output('contact_point', POINT_STAMPED, ('contact_point',), 'm',
           'contact point T, the lowest point of the rim, in C',
           (Column('contact_x_m', 'contact_x[mm]', MILLIMETRES),
            Column('contact_y_m', 'contact_y[mm]', MILLIMETRES),
            Column('contact_z_m', 'contact_z[mm]', MILLIMETRES))),
    Output('jacking_height', FLOAT64, ('jacking_height',), 'm',
           'steer jacking h = −R_w cos γ0 − z_T (−R_w − z_T for an upright wheel): how far the '
           'body at this wheel must rise to keep T on the ground; positive: it rises',
           (Column('jacking_height_m', 'jacking[mm]', MILLIMETRES),)),
    Output('kingpin_moment', FLOAT64, ('kingpin_moment',), 'N·m',
           "moment M = û·((T − P) × F + τ) about the kingpin of the ground's force F and couple "
           'τ on the tyre at T (`tyre_wrench`, else F = (0, 0, `vertical_load`)); positive '
           'turns the wheel towards positive δ',
           (Column('kingpin_moment_nm', 'moment[Nm]'),)),
    Output('road_wheel_angle', FLOAT64, ('road_wheel_angle',), 'rad',
           'road-wheel angle ψ = atan2(r21, r11): the heading of the wheel in the ground plane '
           '(static toe included), positive left',
           (Column('road_wheel_angle_rad', 'psi[deg]', DEGREES),)),
)

# Output topic -> message type, in table order.
OUTPUT_TOPICS = {output.topic: output.msgtype for output in OUTPUTS}

# The steered axle (axle.py). Each wheel publishes the wheel's outputs and its kingpin angle
# under left/ and right/, positions in frame A; then the axle's own outputs. Quantities are
# named side.quantity for a wheel's, plain for the axle's.
STEERING_ANGLE_OUTPUT = Output(
    'steering_angle', FLOAT64, ('steering_angle',), 'rad',
    "kingpin angle δ of this wheel, the linkage's answer to the steering-wheel angle",
    (Column('steering_angle_rad', 'delta[deg]', DEGREES),))
# The axle node's inputs (axle_node.py): the steering-wheel angle (the output's topic, which the
# node then does not publish), the bicycle angle as Float64 or in an AckermannDriveStamped
# (ACKERMANN_TYPE), or joint_states; a tyre wrench per wheel.
STEERING_WHEEL_ANGLE_TOPIC = 'steering_wheel_angle'
BICYCLE_ANGLE_CMD_TOPIC = 'bicycle_angle_cmd'
ACKERMANN_CMD_TOPIC = 'ackermann_cmd'
# The input topic of each value of the axle node's parameter input (parameters.AXLE_INPUT_CHOICES)
# without a steering_joint: the node subscribes to it, the bag tool reads it by default.
AXLE_INPUT_TOPICS = {'steering_wheel': STEERING_WHEEL_ANGLE_TOPIC,
                     'bicycle': BICYCLE_ANGLE_CMD_TOPIC,
                     'ackermann': ACKERMANN_CMD_TOPIC}
AXLE_TYRE_WRENCH_TOPICS = tuple(f'{side}/{TYRE_WRENCH_TOPIC}' for side in SIDES)
# Of a wheel's outputs, these keep their title in the axle's readable tables.
AXLE_TABLE_QUANTITIES = ('steering_angle', 'road_wheel_angle', 'camber')


def side_output(side, output):
    """Return the Output of one wheel of the axle: topic side/topic, columns side_column."""
    shown = any(name in AXLE_TABLE_QUANTITIES for name in output.quantities)
    return output._replace(
        topic=f'{side}/{output.topic}',
        quantities=tuple(f'{side}.{name}' for name in output.quantities),
        # Positions of the axle's wheels are in A, not in each wheel's C.
        meaning=f"{side} wheel: {output.meaning.replace(' in C', ' in A')}",
        columns=tuple(column._replace(csv=f'{side}_{column.csv}',
                                      title=f'{side[0].upper()}_{column.title}' if shown else '')
                      for column in output.columns))


AXLE_OUTPUTS_BEFORE_WHEELS = (
    Output('steering_wheel_angle', FLOAT64, ('steering_wheel_angle',), 'rad',
           'steering-wheel angle θ, positive turns left (not published when it is the input)',
           (Column('steering_wheel_angle_rad', 'theta[deg]', DEGREES),)),
    Output('bicycle_angle', FLOAT64, ('bicycle_angle',), 'rad',
           'bicycle angle ψ_b: cot ψ_b = (cot ψ_L + cot ψ_R)/2, the single road-wheel angle of '
           'the stack, positive left',
           (Column('bicycle_angle_rad', 'psi_b[deg]', DEGREES),)),
)
AXLE_OUTPUTS_AFTER_WHEELS = (
    Output('steering_wheel_torque', FLOAT64, ('steering_wheel_torque',), 'N·m',
           "torque Q = M_L ∂δ_L/∂θ + M_R ∂δ_R/∂θ of the ground's loads on the steering wheel, "
           'positive turning it left (the self-centring torque is negative for θ > 0)',
           (Column('steering_wheel_torque_nm', 'Q[Nm]'),)),
    Output('rack_force', FLOAT64, ('rack_force',), 'N',
           "force of the ground's loads on the rack along +y_A, Q = rack force · dr/dθ (rack "
           'linkage only)',
           (Column('rack_force_n', 'rack[N]'),)),
    Output('body_lift', FLOAT64, ('body_lift',), 'm',
           'body lift (h_L + h_R)/2 from the two jacking heights; positive: the body rises',
           (Column('body_lift_m', 'lift[mm]', MILLIMETRES),)),
    Output('body_roll', FLOAT64, ('body_roll',), 'rad',
           'body roll atan2(h_L − h_R, track); positive: the left side rises more',
           (Column('body_roll_rad', 'roll[deg]', DEGREES),)),
    Output('ackermann_error', FLOAT64, ('ackermann_error',), 'rad',
           "Ackermann error |ψ_o| − |ψ_o*|: the outer wheel's angle against ideal Ackermann's "
           "for the inner wheel's; positive: towards parallel steer",
           (Column('ackermann_error_rad', 'ack_err[deg]', DEGREES),)),
    Output('ackermann_percentage', FLOAT64, ('ackermann_percentage',), '%',
           'realised Ackermann percentage 100 (cot ψ_R − cot ψ_L)/(track/wheelbase), where '
           '|ψ_b| ≥ 0.5°',
           (Column('ackermann_percentage', 'ack[%]'),), published=False),
)
AXLE_OUTPUTS = AXLE_OUTPUTS_BEFORE_WHEELS + tuple(
    side_output(side, output) for side in SIDES
    for output in (STEERING_ANGLE_OUTPUT,) + OUTPUTS) + AXLE_OUTPUTS_AFTER_WHEELS

# What fills the axle's outputs, in the order axle_quantity_values gives them.
AXLE_QUANTITIES = ('steering_wheel_angle', 'bicycle_angle') + tuple(
    f'{side}.{name}' for side in SIDES for name in ('steering_angle',) + QUANTITIES) + (
    'steering_wheel_torque', 'rack_force', 'body_lift', 'body_roll', 'ackermann_error',
    'ackermann_percentage')


def published_axle_outputs(theta_is_input, linkage):
    """
    Return the rows of AXLE_OUTPUTS published for an input and a linkage, in table order.

    The published ones, but steering_wheel_angle when the steering-wheel angle theta is the
    input itself (theta_is_input) and rack_force for a linkage other than 'rack'.
    """
    dropped = {STEERING_WHEEL_ANGLE_TOPIC} if theta_is_input else set()
    if linkage != 'rack':
        dropped.add('rack_force')
    return tuple(output for output in AXLE_OUTPUTS
                 if output.published and output.topic not in dropped)


def quantity_values(geometry, state, force, torque=None):
    """
    Return the tuple over QUANTITIES of a kinematics.WheelState of geometry.

    force (N) and torque (N m, None: no couple), in C: the ground's wrench on the tyre at the
    contact point, for kingpin_moment. Floats and 3-sequences for a float state (no numpy),
    arrays (..., 3) broadcast against an array state.
    """
    return (*state, kingpin_moment_at(geometry, state.contact_point, force, torque))


def axle_quantity_values(axle, state, wrenches):
    """
    Return the tuple over AXLE_QUANTITIES of an axle.AxleState of axle.

    wrenches: ((force, torque) of the left wheel, the same of the right), the ground's wrench on
    each tyre at its contact point, in A (N, N m; torque None: no couple), for the kingpin
    moments and so the steering-wheel torque. Floats for a float state, arrays broadcast.
    """
    wheels = [quantity_values(side, wheel, force, torque) for side, wheel, (force, torque)
              in zip(axle.sides, state.wheels, wrenches)]
    torque = steering_wheel_torque(state, tuple(values[-1] for values in wheels))
    (left_delta, right_delta), (left, right) = state.steering_angles, wheels
    return (state.steering_wheel_angle, state.bicycle_angle, left_delta, *left, right_delta,
            *right, torque, rack_force(axle, torque), state.body_lift, state.body_roll,
            state.ackermann_error, state.ackermann_percentage)


# The steering system's quantities: axle_steering_values fills them from the linkage and the
# two wheels' contact points alone, for a node that reads nothing else.
_STEERING_NAMES = ('steering_wheel_angle', 'steering_wheel_torque', 'rack_force')
AXLE_STEERING_QUANTITIES = frozenset(_STEERING_NAMES)
_THETA, _TORQUE, _RACK_FORCE = (AXLE_QUANTITIES.index(name) for name in _STEERING_NAMES)


def axle_steering_values(axle, theta, wrenches):
    """
    Return a list over AXLE_QUANTITIES of which only AXLE_STEERING_QUANTITIES are filled.

    Their numbers are axle_quantity_values' of solve_axle(axle, theta) with these wrenches
    (the same meaning); the others are None. axle.steering_wheel_torque_at: a float theta
    solves only the linkage and the two wheels' contact points.
    """
    values = [None] * len(AXLE_QUANTITIES)
    torque = steering_wheel_torque_at(axle, theta, wrenches)
    values[_THETA], values[_TORQUE], values[_RACK_FORCE] = (
        theta, torque, rack_force(axle, torque))
    return values


def quantity_indices(output, quantities=QUANTITIES):
    """Return the positions in quantities (QUANTITIES, AXLE_QUANTITIES) that fill an Output."""
    return tuple(quantities.index(name) for name in output.quantities)


def output_numbers(output, values, shape=(), quantities=QUANTITIES):
    """
    Return the numbers of an Output, shape + (len(output.columns),), in its columns' order.

    values: a tuple over quantities (quantity_values, axle_quantity_values) of steering angles
    of this shape.
    """
    return np.concatenate([np.reshape(values[quantities.index(name)], shape + (-1,))
                           for name in output.quantities], axis=-1)
