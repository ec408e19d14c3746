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
the steering input: its message type and the JointState joint, if any. conversion.convert()
asks it for the outputs to write, the per-wheel tyre wrench defaults, how input angles become
the solved angle (and why one is unreachable), the state and quantities of a chunk of solved
angles and each wheel's state for /tf; everything else (decoding, wrenches by bag time, CDR,
storage, atomic output) is the same code for both. MODELS maps the tool's --axle choice to the
class: a new axle output is a row of interface.AXLE_OUTPUTS.
"""

from ..axle import SIDES
from ..axle import solve_axle
from ..axle import steering_wheel_angle_from_bicycle_angle
from ..axle import within_reach
from ..interface import ACKERMANN_TYPE
from ..interface import AXLE_INPUT_TOPICS
from ..interface import AXLE_QUANTITIES
from ..interface import axle_quantity_values
from ..interface import AXLE_TYRE_WRENCH_TOPICS
from ..interface import JOINT_STATES_TOPIC
from ..interface import OUTPUTS
from ..interface import published_axle_outputs
from ..interface import QUANTITIES
from ..interface import quantity_values
from ..interface import STEERING_ANGLE_TOPIC
from ..interface import TYRE_WRENCH_TOPIC
from ..kinematics import solve
from ..kinematics import steering_angle_from_road_wheel_angle
from ..parameters import AXLE_TABLE
from ..parameters import WHEEL_TABLE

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
    wheel: one tyre wrench topic and one pair of /tf transforms each); wrench_topics (the
    default tyre wrench topic per wheel); ackermann_angle (what drive.steering_angle of an
    AckermannDriveStamped input is to it). Instances: geometry, frame_id, tyre_wrench_timeout
    (s), vertical_loads (N, per wheel), outputs (the Outputs written, in order), unreachable
    (the skip reason of input angles the model cannot reach, or None if it reaches every finite
    angle). Methods: input_topic(values, joint) (static: the default input topic),
    tf_child_frames(child_frame) (class: each wheel's /tf child frame of --tf),
    solve_inputs(angles) (the angles it solves, rad, (n,), NaN where unreachable),
    solve(solved) (the state of a chunk of them), quantity_values(state, wrenches) (the tuple
    over quantities; wrenches: per wheel (forces, torques), N and N m in the outputs' frame,
    (n, 3) each) and wheel_states(state) (each wheel's kinematics.WheelState, for /tf).
    """

    wheels = ('',)

    def __init__(self, values):
        self.geometry = self.table.build(values)
        self.frame_id = values['frame_id']
        self.tyre_wrench_timeout = values['tyre_wrench_timeout']

    @classmethod
    def tf_child_frames(cls, child_frame):
        """Return per wheel the /tf child frame of --tf child_frame."""
        return (child_frame,)


class WheelModel(Model):
    """
    One wheel steered about its kingpin (kinematics.py): the steer_tyre_kinematics node.

    Its input is the kingpin angle delta, or with input_angle road_wheel (and always from an
    AckermannDriveStamped) the road-wheel angle psi, solved into delta.
    """

    kind = 'wheel'
    table = WHEEL_TABLE
    quantities = QUANTITIES
    outputs = OUTPUTS
    wrench_topics = ('/' + TYRE_WRENCH_TOPIC,)
    ackermann_angle = 'the road-wheel angle psi, solved into delta'

    def __init__(self, values, joint, msgtype):
        super().__init__(values)
        self.vertical_loads = (values['vertical_load'],)
        self.road_wheel = values['input_angle'] == 'road_wheel' or msgtype == ACKERMANN_TYPE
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

    def solve(self, delta):
        """Return the kinematics.WheelState of kingpin angles delta, (n,)."""
        return solve(self.geometry, delta)

    def quantity_values(self, state, wrenches):
        """Return the quantities of a WheelState under ((forces, torques),)."""
        ((forces, torques),) = wrenches
        return quantity_values(self.geometry, state, forces, torques)

    def wheel_states(self, state):
        """Return (state,): the lone wheel's."""
        return (state,)


class AxleModel(Model):
    """
    The steered axle (axle.py): the steer_axle_kinematics node, positions in frame A.

    Its input is the steering-wheel angle theta (Float64, or a JointState joint), or with input
    'bicycle' or 'ackermann' (and always from an AckermannDriveStamped: its
    drive.steering_angle) the bicycle angle psi_b, solved into theta by the core's inverse, as
    the node's. The outputs are the node's,
    interface.published_axle_outputs: steering_wheel_angle only when theta is not the Float64
    input itself, rack_force only for the rack linkage.
    """

    kind = 'axle'
    table = AXLE_TABLE
    quantities = AXLE_QUANTITIES
    wheels = SIDES
    wrench_topics = tuple('/' + topic for topic in AXLE_TYRE_WRENCH_TOPICS)
    ackermann_angle = 'the bicycle angle psi_b, solved into the steering-wheel angle theta'

    def __init__(self, values, joint, msgtype):
        super().__init__(values)
        self.vertical_loads = tuple(values[f'{side}.vertical_load'] for side in SIDES)
        self.bicycle = values['input'] != 'steering_wheel' or msgtype == ACKERMANN_TYPE
        self.unreachable = (SKIP_BICYCLE_UNREACHABLE if self.bicycle
                            else SKIP_STEERING_WHEEL_UNREACHABLE)
        self.outputs = published_axle_outputs(not self.bicycle and joint is None,
                                              self.geometry.linkage)

    @staticmethod
    def input_topic(values, joint):
        """Return the default input topic: the node's for the input parameter, or /joint_states."""
        return '/' + (JOINT_STATES_TOPIC if joint is not None
                      else AXLE_INPUT_TOPICS[values['input']])

    def solve_inputs(self, angles):
        """Return the steering-wheel angles theta (rad) of input angles; NaN if unreachable."""
        if self.bicycle:
            return steering_wheel_angle_from_bicycle_angle(self.geometry, angles)
        return within_reach(self.geometry, angles)

    def solve(self, theta):
        """Return the axle.AxleState of steering-wheel angles theta, (n,)."""
        return solve_axle(self.geometry, theta)

    def quantity_values(self, state, wrenches):
        """Return the quantities of an AxleState under the wrenches (left, right)."""
        return axle_quantity_values(self.geometry, state, wrenches)

    def wheel_states(self, state):
        """Return the left and right wheels' WheelStates, positions in A."""
        return state.wheels

    @classmethod
    def tf_child_frames(cls, child_frame):
        """Return the left and right wheels' child frames: {side} of child_frame replaced."""
        return tuple(child_frame.replace(SIDE_PLACEHOLDER, side) for side in SIDES)


MODELS = {model.kind: model for model in (WheelModel, AxleModel)}
