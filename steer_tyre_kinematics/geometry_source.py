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
Where a node's geometry comes from: its parameters, or the vehicle's URDF.

One GeometrySource per node (publishing.SteeringNode owns it) turns the node's parameter values
into the geometry it solves with, from one of three places:

* ``parameters``, while ``urdf_steering_joint`` is empty (the axle node: both
  ``left.urdf_steering_joint`` and ``right.urdf_steering_joint``): the table's build, positions in
  frame C (the axle's A), header frame_id = ``frame_id``;
* the ``robot_description parameter``, the URDF text, when the joint is set and it is not empty;
* the ``robot_description topic`` (std_msgs/msg/String, reliable, transient local, depth 1, as
  robot_state_publisher publishes it) while the joint is set and the parameter is empty: the
  latest valid message, so a new description takes effect at run time. Before the first, the node
  has no geometry and ignores its inputs (diagnostics.NO_GEOMETRY).

From a URDF, urdf.py (wheel_from_urdf, axle_from_urdf) derives the geometry parameters and frame B;
the source adds them, with ``frame_id`` = B and the steering joints' names for publish_joint_states
(``steering_joint_name``, ``left.`` and ``right.``), to every parameter change (a
pre-set-parameters callback), so that ``ros2 param get`` shows them, and refuses a change that sets
one of them to another value by hand, naming it. The geometry is then built placed in B
(kinematics.PlacedKingpin; the axle of urdf.axle_geometry, as the tools build it, moved by A's
origin in B: axle.placed_axle), so that every position the node publishes or draws (W, T, T0, P and
the ground of the jacking height, the markers, the /tf transforms from frame_id = B) is in B,
through the same code as from parameters. The steering joints' limits (as delta) bound the inputs
the node takes (``steering_limits``).

A description that does not parse or does not fit (urdf.UrdfError) is one reason: a parameter
change fails with it, a topic message is ignored with a throttled warning and counted on
/diagnostics, and the geometry in force stays; at start-up the node exits 1 with it. Parsing is
done once per description and selection (the last one is kept), never per input.
"""

from typing import NamedTuple

from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from std_msgs.msg import String

from .axle import placed_axle
from .axle import SIDES
from .interface import ROBOT_DESCRIPTION_QOS_DEPTH
from .interface import ROBOT_DESCRIPTION_TOPIC
from .interface import ROBOT_DESCRIPTION_TYPE
from .kinematics import PlacedKingpin
from .parameters import ParameterError
from .urdf import axle_from_urdf
from .urdf import axle_geometry
from .urdf import UrdfError
from .urdf import wheel_from_urdf
from .wire import decode_string

DESCRIPTION_QOS = QoSProfile(depth=ROBOT_DESCRIPTION_QOS_DEPTH,
                             reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
PARAMETERS_SOURCE = 'parameters'
PARAMETER_SOURCE = 'robot_description parameter'
TOPIC_SOURCE = 'robot_description topic'
UNBOUNDED = (float('-inf'), float('inf'))


class UrdfDoor(NamedTuple):
    """How one node's geometry comes from a URDF: the parameters that select it and the reads."""

    joints: tuple
    """The parameters naming the steering joints; the URDF is the source when all are set."""
    selection: tuple
    """Every parameter read besides the description: the joints, wheel links, base frame."""
    read: object
    """(description, values) -> the urdf.UrdfWheel or urdf.UrdfAxle; raises urdf.UrdfError."""
    place: object
    """(that, values) -> the geometry, positions in B; raises ValueError or ParameterError."""
    wheels: object
    """That -> its UrdfWheels, as a tuple."""
    joint_names: tuple
    """The parameters naming each of those wheels' joint in joint_states, in their order."""


def _wheel_read(description, values):
    return wheel_from_urdf(description, values['urdf_steering_joint'],
                           values['urdf_wheel_link'] or None, values['urdf_base_frame'] or None)


def _axle_read(description, values):
    return axle_from_urdf(description, *(values[f'{side}.urdf_steering_joint'] for side in SIDES),
                          *(values[f'{side}.urdf_wheel_link'] or None for side in SIDES),
                          values['urdf_base_frame'] or None)


WHEEL_DOOR = UrdfDoor(('urdf_steering_joint',),
                      ('urdf_steering_joint', 'urdf_wheel_link', 'urdf_base_frame'), _wheel_read,
                      lambda wheel, values: PlacedKingpin(wheel.geometry, wheel.origin),
                      lambda wheel: (wheel,), ('steering_joint_name',))
AXLE_DOOR = UrdfDoor(tuple(f'{side}.urdf_steering_joint' for side in SIDES),
                     tuple(f'{side}.{name}' for side in SIDES
                           for name in ('urdf_steering_joint', 'urdf_wheel_link'))
                     + ('urdf_base_frame',), _axle_read,
                     # urdf.axle_geometry: A midway between the wheel centres, as the tools have.
                     lambda axle, values: placed_axle(axle_geometry(axle, values), axle.origin),
                     lambda axle: (axle.left, axle.right),
                     tuple(f'{side}.steering_joint_name' for side in SIDES))


def derived_values(urdf, door):
    """
    Return the parameter values a urdf.UrdfWheel or UrdfAxle sets (door: its UrdfDoor).

    Its geometry, frame_id B and the name of each wheel's steering joint in joint_states.
    """
    return dict(urdf.parameters, frame_id=urdf.base_frame,
                **{name: wheel.steering_joint
                   for name, wheel in zip(door.joint_names, door.wheels(urdf))})


class GeometrySource:
    """
    Where one node's geometry comes from, and the robot_description subscription while needed.

    node: the SteeringNode, whose _values are the parameter values in force; table: its
    parameters.ParameterTable; door: WHEEL_DOOR or AXLE_DOOR; throttle_s: the least time between
    two warnings about the topic's messages. The node calls derived() and build() on a change
    (the callback of set_parameters), and commit() once it took what build() gave.
    """

    def __init__(self, node, table, door, throttle_s):
        self._node, self._table, self._door, self._throttle_s = node, table, door, throttle_s
        # (description, selection) -> the urdf.py result or its UrdfError: the last read.
        self._read_key = self._read_result = None
        # The latest valid description of the topic in force, and one being tried.
        self._topic_text = self._candidate_text = None
        self._subscription = None
        # The urdf.py result in force; None from parameters or before the topic's first.
        self.urdf = None
        self.descriptions_ignored = 0
        self.last_ignored = ''
        node.add_pre_set_parameters_callback(self._with_derived)

    def selected(self, values):
        """Return whether values take the geometry from a URDF (every steering joint set)."""
        return all(values[name] for name in self._door.joints)

    def kind(self, values):
        """Return where values' geometry comes from: one of the three *_SOURCE."""
        if not self.selected(values):
            return PARAMETERS_SOURCE
        return PARAMETER_SOURCE if values['robot_description'] else TOPIC_SOURCE

    def _description(self, values):
        """Return the URDF text of values: the parameter's, else the topic's (None: none yet)."""
        if values['robot_description']:
            return values['robot_description']
        return self._candidate_text if self._candidate_text is not None else self._topic_text

    def _read(self, description, values):
        """Return urdf.py's result for description and values (the last is kept); or raise."""
        key = (description, *(values[name] for name in self._door.selection))
        if key != self._read_key:
            try:
                self._read_result = self._door.read(description, values)
            except UrdfError as error:
                self._read_result = error
            self._read_key = key
        if isinstance(self._read_result, UrdfError):
            raise ParameterError(f'{self.kind(values)}: {self._read_result}')
        return self._read_result

    def derived(self, values, named=()):
        """
        Return the parameter values the URDF of values derives ({} from parameters or none yet).

        named: the parameters a change sets; one of them that the URDF derives, set to another
        value, is refused. Raises ParameterError with one reason.
        """
        joints = self._door.joints
        if not self.selected(values):
            unset = [name for name in joints if not values[name]]
            if len(unset) < len(joints):
                raise ParameterError(f'{" and ".join(unset)} must be set with '
                                     f'{" and ".join(sorted(set(joints) - set(unset)))}: '
                                     'an axle takes both wheels from the URDF or neither')
            return {}
        description = self._description(values)
        if description is None:
            return {}
        derived = derived_values(self._read(description, values), self._door)
        for name in named:
            if name in derived and values[name] != derived[name]:
                raise ParameterError(
                    f'{name} is set from the URDF ({self.kind(values)}: {derived[name]!r}) '
                    f'while {" and ".join(joints)} {"are" if len(joints) > 1 else "is"} set; '
                    f'empty {joints[0]} to set it by hand')
        return derived

    def set_declared(self, values, given):
        """
        Set the node's derived parameters of its declared values (while it declares them).

        given: the parameters that the params files and the command line set. Those of them the
        URDF derives, given other values, take the URDF's, with a warning naming them. Raises
        ParameterError with one reason.
        """
        derived = self.derived(values)
        replaced = [name for name in derived if name in given and values[name] != derived[name]]
        if replaced:
            self._node.get_logger().warning(
                f'the {self.kind(values)} sets {", ".join(replaced)}: the values given for them '
                'are not used')
        if derived:
            result = self._node.set_parameters_atomically(
                [Parameter(name, value=value) for name, value in derived.items()])
            if not result.successful:
                raise ParameterError(result.reason)

    def warn_without_geometry(self, values):
        """Warn, throttled, of a steering input ignored before the topic's first description."""
        self._node.get_logger().warning(
            f'ignoring a steering input: no geometry yet, from the {self.description(values)}',
            throttle_duration_sec=self._throttle_s)

    def _with_derived(self, parameters):
        """
        Add to a parameter change the derived values it does not set, where they differ.

        The pre-set-parameters callback: a change that keeps or makes a URDF the source also
        sets the geometry parameters and frame_id as the URDF gives them; build() checks those
        it sets itself.
        """
        values = dict(self._node._values)
        values.update((parameter.name, parameter.value) for parameter in parameters
                      if parameter.name in values)
        try:
            derived = self.derived(values)
        except ParameterError:
            return parameters      # build() gives the reason
        named = {parameter.name for parameter in parameters}
        return parameters + [Parameter(name, value=value) for name, value in derived.items()
                             if name not in named and values[name] != value]

    def build(self, values, named=()):
        """
        Return the geometry of values, None while waiting for the topic's first description.

        From the URDF, values hold its derived values (the pre-set callback added them); named
        as for derived(). Raises ParameterError with one reason.
        """
        derived = self.derived(values, named)
        if not self.selected(values):
            return self._table.build(values)
        if not derived:
            return None
        urdf = self._read(self._description(values), values)
        try:
            return self._door.place(urdf, values)
        except (ValueError, ParameterError) as error:
            raise ParameterError(f'{self.kind(values)}: {error}') from None

    def urdf_of(self, values):
        """
        Return the urdf.py result (UrdfWheel, UrdfAxle) of values; None: parameters, or none yet.

        During a change, that of the description being tried; after build() accepted values.
        """
        description = self.selected(values) and self._description(values)
        return self._read(description, values) if description else None

    def commit(self, values):
        """Make the URDF of values the one in force; (un)subscribe the topic as they need."""
        self.urdf = self.urdf_of(values)
        if self._candidate_text is not None:
            self._topic_text, self._candidate_text = self._candidate_text, None
        wanted = self.kind(values) == TOPIC_SOURCE
        if wanted and self._subscription is None:
            self._subscription = self._node.create_subscription(
                String, ROBOT_DESCRIPTION_TOPIC, self._on_description, DESCRIPTION_QOS, raw=True)
        elif not wanted and self._subscription is not None:
            self._node.destroy_subscription(self._subscription)
            self._subscription = self._topic_text = None

    def steering_limits(self):
        """Return each wheel's (low, high) of delta, rad, in force: its URDF joint's limits."""
        if self.urdf is None:
            return (UNBOUNDED,) * len(self._door.joints)
        return tuple(wheel.steering_limits for wheel in self._door.wheels(self.urdf))

    def _on_description(self, data):
        """Take a robot_description message as the geometry, or ignore it with one reason."""
        text = decode_string(data)
        if text is None:
            reason = f'{len(data)} bytes that are no {ROBOT_DESCRIPTION_TYPE}'
        else:
            # Bytes that are not UTF-8 stay so (lone surrogates), which urdf.py refuses.
            text = text.decode('utf-8', errors='surrogateescape')
            if text == self._topic_text:
                return      # the description in force again (robot_state_publisher republishes)
            self._candidate_text = text
            # The change that takes it: the derived values that differ (the pre-set callback).
            result = self._node.set_parameters_atomically(
                [Parameter('robot_description', value='')])
            self._candidate_text = None
            if result.successful:
                self._node.get_logger().info(
                    f'new geometry from the {self.description(self._node._values)}')
                return
            reason = result.reason
        self.descriptions_ignored += 1
        self.last_ignored = reason
        self._node.get_logger().warning(
            f'ignoring a message on {self._subscription.topic_name}: {reason}; the geometry in '
            'force stays', throttle_duration_sec=self._throttle_s)

    def description(self, values):
        """Return where the geometry in force comes from, for the logs: joints, links, B."""
        kind = self.kind(values)
        if kind == PARAMETERS_SOURCE:
            return kind
        if kind == TOPIC_SOURCE and self._subscription is not None:
            kind = f'{kind} {self._subscription.topic_name}'
        if self.urdf is None:
            return f'{kind}, none received yet'
        wheels = ', '.join(f'joint {wheel.steering_joint!r} with wheel link {wheel.wheel_link!r}'
                           for wheel in self._door.wheels(self.urdf))
        return f'{kind} ({wheels}, frame B {self.urdf.base_frame!r})'

    def status_values(self, values):
        """Return the (key, value) pairs of /diagnostics about the geometry's source."""
        pairs = [('geometry source', self.description(values))]
        if self.kind(values) == TOPIC_SOURCE:
            pairs += [('robot_description messages ignored', str(self.descriptions_ignored)),
                      ('last robot_description ignored', self.last_ignored or 'none')]
        return pairs
