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
What the bag tool converts: a wheel or a steered axle, behind one small interface.

A model is built from parameter values (its table's, parameters.WHEEL_TABLE or AXLE_TABLE) and
the JointState joint of the input, if any. conversion.convert() asks it for the outputs to
write, the per-wheel tyre wrench defaults, how input angles become the solved angle (and why one
is unreachable) and the quantities of a chunk of solved angles; everything else (decoding,
wrenches by bag time, CDR, storage, atomic output) is the same code for both. MODELS maps the
tool's --axle choice to the class: a new axle output is a row of interface.AXLE_OUTPUTS.
"""

import numpy as np

from ..axle import SIDES
from ..axle import solve_axle
from ..axle import steering_wheel_angle_from_bicycle_angle
from ..interface import AXLE_OUTPUTS
from ..interface import AXLE_QUANTITIES
from ..interface import axle_quantity_values
from ..interface import JOINT_STATES_TOPIC
from ..interface import OUTPUTS
from ..interface import POSE_STAMPED
from ..interface import QUANTITIES
from ..interface import quantity_indices
from ..interface import quantity_values
from ..interface import STEERING_ANGLE_TOPIC
from ..interface import TYRE_WRENCH_TOPIC
from ..kinematics import solve
from ..kinematics import steering_angle_from_road_wheel_angle
from ..parameters import AXLE_TABLE
from ..parameters import WHEEL_TABLE

# The axle's Float64 inputs: the steering-wheel angle theta, or the bicycle angle psi_b.
STEERING_WHEEL_ANGLE_TOPIC = 'steering_wheel_angle'
BICYCLE_ANGLE_COMMAND_TOPIC = 'bicycle_angle_cmd'
# Placeholder of --tf CHILD_FRAME for the axle: each wheel's side.
SIDE_PLACEHOLDER = '{side}'

SKIP_ROAD_WHEEL_UNREACHABLE = 'road-wheel angle beyond reach'
SKIP_STEERING_WHEEL_UNREACHABLE = 'steering-wheel angle beyond reach'
SKIP_BICYCLE_UNREACHABLE = 'bicycle angle beyond reach'


class Model:
    """
    What convert() needs of a kind of subject; subclasses set the class attributes.

    Class attributes: kind ('wheel', 'axle'); table (the ParameterTable of its params file);
    quantities (the tuple its quantity values follow); wheels (a name per wheel, '' for the lone
    wheel: one tyre wrench topic and one /tf transform each); wrench_topics (the default tyre
    wrench topic per wheel). Instances: geometry, frame_id, tyre_wrench_timeout (s),
    vertical_loads (N, per wheel), outputs (the Outputs written, in order), unreachable (the skip
    reason of input angles the model cannot reach, or None if it reaches every finite angle).
    Methods: input_topic(values, joint) (static: the default input topic), solve_inputs(angles)
    (the angles it solves, rad, (n,), NaN where unreachable) and quantity_values(solved,
    wrenches) (the tuple over quantities; wrenches: per wheel (forces, torques), N and N m in
    the outputs' frame, (n, 3) each).
    """

    wheels = ('',)

    def __init__(self, values):
        self.geometry = self.table.build(values)
        self.frame_id = values['frame_id']
        self.tyre_wrench_timeout = values['tyre_wrench_timeout']

    @property
    def pose_indices(self):
        """Return per wheel the positions in quantities of its wheel pose (centre, rotation)."""
        return tuple(quantity_indices(output, self.quantities) for output in self.outputs
                     if output.msgtype == POSE_STAMPED)

    def tf_child_frames(self, child_frame):
        """Return per wheel the /tf child frame of --tf child_frame."""
        return (child_frame,)


class WheelModel(Model):
    """One wheel steered about its kingpin (kinematics.py): the steer_tyre_kinematics node."""

    kind = 'wheel'
    table = WHEEL_TABLE
    quantities = QUANTITIES
    outputs = OUTPUTS
    wrench_topics = ('/' + TYRE_WRENCH_TOPIC,)

    def __init__(self, values, joint=None):
        super().__init__(values)
        self.vertical_loads = (values['vertical_load'],)
        self.road_wheel = values['input_angle'] == 'road_wheel'
        self.unreachable = SKIP_ROAD_WHEEL_UNREACHABLE if self.road_wheel else None

    @staticmethod
    def input_topic(values, joint):
        """Return the default input topic: /steering_angle, or /joint_states with a joint."""
        return '/' + (STEERING_ANGLE_TOPIC if joint is None else JOINT_STATES_TOPIC)

    def solve_inputs(self, angles):
        """Return the kingpin angles delta (rad) of input angles; NaN where unreachable."""
        if self.road_wheel:
            return steering_angle_from_road_wheel_angle(self.geometry, angles)
        return angles

    def quantity_values(self, delta, wrenches):
        """Return the quantities of kingpin angles delta, (n,), under ((forces, torques),)."""
        ((forces, torques),) = wrenches
        return quantity_values(self.geometry, solve(self.geometry, delta), forces, torques)


class AxleModel(Model):
    """
    The steered axle (axle.py): the steer_axle_kinematics node, positions in frame A.

    Its input is the steering-wheel angle theta (Float64, or a JointState joint), or with input
    'bicycle' the bicycle angle psi_b, solved into theta by the core's inverse. The
    steering_wheel_angle output is left out when theta is the Float64 input itself, and
    rack_force for the ackermann linkage, which has no rack, as the node leaves them out.
    """

    kind = 'axle'
    table = AXLE_TABLE
    quantities = AXLE_QUANTITIES
    wheels = SIDES
    wrench_topics = tuple(f'/{side}/{TYRE_WRENCH_TOPIC}' for side in SIDES)

    def __init__(self, values, joint=None):
        super().__init__(values)
        self.vertical_loads = tuple(values[f'{side}.vertical_load'] for side in SIDES)
        self.bicycle = values['input'] == 'bicycle'
        self.unreachable = (SKIP_BICYCLE_UNREACHABLE if self.bicycle
                            else SKIP_STEERING_WHEEL_UNREACHABLE)
        theta_is_input = not self.bicycle and joint is None
        self.outputs = tuple(
            output for output in AXLE_OUTPUTS if output.published
            and not (output.topic == 'steering_wheel_angle' and theta_is_input)
            and not (output.topic == 'rack_force' and self.geometry.linkage == 'ackermann'))

    @staticmethod
    def input_topic(values, joint):
        """Return the default input topic: of the input parameter, or /joint_states."""
        if joint is not None:
            return '/' + JOINT_STATES_TOPIC
        return '/' + (BICYCLE_ANGLE_COMMAND_TOPIC if values['input'] == 'bicycle'
                      else STEERING_WHEEL_ANGLE_TOPIC)

    def solve_inputs(self, angles):
        """Return the steering-wheel angles theta (rad) of input angles; NaN if unreachable."""
        if self.bicycle:
            return steering_wheel_angle_from_bicycle_angle(self.geometry, angles)
        low, high = self.geometry.reach
        return np.where((angles >= low) & (angles <= high), angles, np.nan)  # as solve_axle

    def quantity_values(self, theta, wrenches):
        """Return the quantities of steering-wheel angles theta, (n,), under the wrenches."""
        return axle_quantity_values(self.geometry, solve_axle(self.geometry, theta), wrenches)

    def tf_child_frames(self, child_frame):
        """Return the left and right wheels' child frames: {side} of child_frame replaced."""
        return tuple(child_frame.replace(SIDE_PLACEHOLDER, side) for side in SIDES)


MODELS = {model.kind: model for model in (WheelModel, AxleModel)}
