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
What the wheel node (node.py) and the axle node (axle_node.py) share.

SteeringNode is a node of one parameter table (parameters.ParameterTable) and one outputs table
(interface.OUTPUTS, interface.AXLE_OUTPUTS). It declares the table's parameters and changes them
all or none, its geometry from where a geometry_source.GeometrySource says (the parameters or
the vehicle's URDF: the robot_description parameter or topic); takes its steering input raw (an
AngleInput, FLOAT64_INPUT or ACKERMANN_INPUT, on a topic of the subclass's, or the position of
joint ``steering_joint`` in ``joint_states``) and decodes it itself (wire.py), stamping the
outputs with its header stamp when it has a non-zero one, else with the node clock; takes tyre
wrenches raw too (best effort, WRENCH_QOS), and decodes, checks, counts and expires them;
publishes through OutputPublishers, one pre-serialised publisher per output, skipping those
nobody subscribes to; and runs the ``markers`` and ``/diagnostics`` timers. A subclass says what
its geometry and state are: it solves an input in _publish and gives its input (_angle_input)
and the pieces of its markers, logs and diagnostics that are its own, and which transforms it
broadcasts on /tf (tf_publisher.TfPublisher; none unless the subclass says so).

When the node clock jumps back (``use_sim_time`` with ``ros2 bag play --loop``), a tyre wrench
received after the new time is dropped, the ages of the inputs restart from the jump, one INFO
line says so and the next /diagnostics report names the jump; a jump forward beyond
``tyre_wrench_timeout`` expires the wrench as any passing of time does.

StopRequest, spin() and main() run either node until SIGINT or SIGTERM.
"""

from functools import partial
import math
import os
import signal
import sys
import tempfile
import time
from typing import NamedTuple

from ackermann_msgs.msg import AckermannDriveStamped

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray
from diagnostic_msgs.msg import DiagnosticStatus
from diagnostic_msgs.msg import KeyValue
from geometry_msgs.msg import WrenchStamped
from rcl_interfaces.msg import FloatingPointRange
from rcl_interfaces.msg import ParameterDescriptor
from rcl_interfaces.msg import SetParametersResult
import rclpy
from rclpy.clock import Clock
from rclpy.clock import ClockChange
from rclpy.clock import ClockType
from rclpy.clock import JumpThreshold
from rclpy.duration import Duration
from rclpy.exceptions import InvalidParameterTypeException
from rclpy.exceptions import InvalidParameterValueException
from rclpy.executors import ExternalShutdownException
from rclpy.executors import SingleThreadedExecutor
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from rclpy.time_source import CLOCK_TOPIC
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64
from visualization_msgs.msg import MarkerArray

from .diagnostics import IGNORE_CAUSES
from .diagnostics import input_status
from .diagnostics import JOINT_ABSENT
from .diagnostics import last_input_time
from .diagnostics import LENGTH_MISMATCH
from .diagnostics import MALFORMED
from .diagnostics import NO_GEOMETRY
from .diagnostics import NON_FINITE_ANGLE
from .diagnostics import NON_FINITE_COMPONENT
from .diagnostics import NON_FINITE_POSITION
from .diagnostics import Tally
from .diagnostics import WRENCH_IGNORE_CAUSES
from .diagnostics import WRONG_FRAME
from .geometry_source import GeometrySource
from .interface import ACKERMANN_TYPE
from .interface import DIAGNOSTICS_TASK
from .interface import DIAGNOSTICS_TOPIC
from .interface import INPUT_QOS_DEPTH
from .interface import JOINT_STATES_TOPIC
from .interface import JOINT_STATES_TYPE
from .interface import LATEST_QOS_DEPTH
from .interface import MARKERS_TOPIC
from .interface import OUTPUT_QOS_DEPTH
from .interface import quantity_indices
from .interface import STEERING_ANGLE_TYPE
from .interface import TF_TOPIC
from .interface import TYRE_WRENCH_TYPE
from .joint_state_publisher import JointStatePublisher
from .messages import joint_state_matcher
from .messages import message_class
from .messages import MESSAGE_TYPES
from .parameters import ParameterError
from .tf_frames import contact_frame_id
from .tf_frames import default_contact_frame_id
from .tf_frames import urdf_frames_problem
from .tf_publisher import TfPublisher
from .wire import decode_ackermann_drive_stamped
from .wire import decode_float64_angle
from .wire import decode_joint_state
from .wire import decode_wrench_stamped

# The executor loop wakes at least this often (s), so a signal ends it within this time.
SPIN_TIMEOUT_S = 1.0
# Bad input is reported at most once per cause in this many seconds (wall time).
WARNING_THROTTLE_S = 2.0
# The highest seconds of a header stamp (builtin_interfaces/msg/Time: int32).
STAMP_SEC_MAX = 2 ** 31 - 1
# The longest period (s) of an rclpy timer, whose int64 nanoseconds it fits: 292 years.
LONGEST_TIMER_PERIOD_S = float((2 ** 63 - 1) // 10 ** 9)
# The shortest period (s) of the node's timers: below, a diagnostics_period in its range would
# time reports nanoseconds apart, or 0 ns (at once, again and again).
SHORTEST_TIMER_PERIOD_S = 0.001
# The outputs' subscriber counts are asked again for an input this long (ns, steady clock)
# after they last were (OutputPublishers): a subscriber that appears misses at most this much
# more of the outputs than its discovery costs it anyway.
SUBSCRIBER_COUNT_PERIOD_NS = 10_000_000

# A parameter's text longer than this is logged by its length and its start.
LOGGED_TEXT_LENGTH = 80

INPUT_RELIABILITY = {
    'reliable': ReliabilityPolicy.RELIABLE,
    'best_effort': ReliabilityPolicy.BEST_EFFORT,
}
OUTPUT_QOS = QoSProfile(depth=OUTPUT_QOS_DEPTH, reliability=ReliabilityPolicy.RELIABLE)
LATEST_QOS = QoSProfile(depth=LATEST_QOS_DEPTH, reliability=ReliabilityPolicy.RELIABLE)
DIAGNOSTIC_LEVELS = (DiagnosticStatus.OK, DiagnosticStatus.WARN)


class AngleInput(NamedTuple):
    """A message type of the steering input angle, as the node subscribes to it: raw."""

    message_class: type
    type_name: str
    """Its ROS 2 type, for the logs and /diagnostics."""
    decode: object
    """Its bytes -> (sec, nanosec, angle): the header stamp, (0, 0) for none; None if malformed."""


FLOAT64_INPUT = AngleInput(Float64, STEERING_ANGLE_TYPE, decode_float64_angle)
# drive.steering_angle (float32) is the angle.
ACKERMANN_INPUT = AngleInput(AckermannDriveStamped, ACKERMANN_TYPE,
                             decode_ackermann_drive_stamped)


def input_qos(reliability):
    """Return the QoS of the input subscription for a value of parameter input_qos."""
    return QoSProfile(depth=INPUT_QOS_DEPTH, reliability=INPUT_RELIABILITY[reliability])


# The tyre wrenches are read BEST_EFFORT (which matches reliable and best-effort senders), whatever
# input_qos: only the latest matters, and a reliable reader cannot get past a sample that Fast
# DDS refuses before the node sees it (an empty, 0-byte one): it waits for it until the sender's
# history no longer holds it, ignoring every later wrench of that sender meanwhile
# (test_node_inputs.py). A best-effort reader drops it and takes the next.
WRENCH_QOS = input_qos('best_effort')


def parameter_descriptor(spec):
    """Return the ParameterDescriptor of a parameters.ParameterSpec."""
    descriptor = ParameterDescriptor(description=spec.description, read_only=spec.read_only,
                                     additional_constraints=spec.allowed())
    if spec.minimum is not None:
        descriptor.floating_point_range = [
            FloatingPointRange(from_value=spec.minimum, to_value=spec.maximum, step=0.0)]
    return descriptor


def describe_value(spec, value):
    """
    Return a parameter value for the logs: with its unit, angles also in degrees.

    A text longer than LOGGED_TEXT_LENGTH (a robot_description) is its length and its start.
    """
    unit = spec.unit
    if isinstance(value, str):
        if len(value) > LOGGED_TEXT_LENGTH:
            return f'{len(value)} characters ({value[:LOGGED_TEXT_LENGTH // 2]!r}...)'
        return repr(value)
    if spec.length:
        return f'{list(value)!r} {unit}'
    if unit == 'rad':
        return f'{value!r} rad ({math.degrees(value):g} deg)'
    return f'{value!r} {unit}'.rstrip()


def describe_wrench(force, torque):
    """Return the wrench in force of one wheel for /diagnostics: tyre wrench or static load."""
    return (f'yes: force {force} N, couple {torque} N m' if torque is not None
            else f'no: vertical_load {force[2]!r} N')


def guard_clock_topic(node):
    """
    Have the node's rclpy time source ignore a /clock that no header stamp holds, with a warning.

    rclpy's callback raises on a negative time (and the node would end), and the outputs'
    stamps (builtin_interfaces/msg/Time) hold 0 to 2**31 - 1 s. rclpy 7.1.6's TimeSource
    subscribes its clock_callback while use_sim_time is true: the guard replaces it, and
    the subscription if there is one already.
    """
    source = node._time_source
    clock_callback = source.clock_callback

    def guarded(message):
        seconds = message.clock.sec + message.clock.nanosec // 10**9
        if not 0 <= seconds <= STAMP_SEC_MAX:
            node.get_logger().warning(
                f'ignoring a {CLOCK_TOPIC} message at {seconds} s: stamps hold 0 to '
                f'{STAMP_SEC_MAX} s', throttle_duration_sec=WARNING_THROTTLE_S)
            return
        clock_callback(message)

    source.clock_callback = guarded
    if source._clock_sub is not None:
        node.destroy_subscription(source._clock_sub)
        source._clock_sub = None
        source._subscribe_to_clock_topic()


class OutputPublishers:
    """
    A node's publishers of the rows of an outputs table, and the encoders of their bytes.

    One publisher per advertised row (interface.Output), with the output QoS. For each input,
    refresh() and then publish(), which encodes each output (messages.MESSAGE_TYPES' encoder,
    built again when frame_id changes) and writes it, but only where someone subscribes; between
    the two, read names the quantities those outputs need, so that a node may compute no other.
    The subscriber counts are asked of the middleware again by refresh() once
    SUBSCRIBER_COUNT_PERIOD_NS has passed since they last were: for every input below
    100 Hz, at 1 kHz for one in ten (23 calls of get_subscription_count cost the axle node 17 us
    per input back to back, 33 us at 1 kHz with the caches cold). Publishers' matched events
    would do it without asking, but rclpy 7.1.6's EventsExecutor crashes (SIGSEGV) once a
    publisher with a matched callback is destroyed, as advertise() does. publish() calls the
    publishers' rcl handles directly: rclpy's Publisher.get_subscription_count and publish hold
    the handle for each call, which adds 0.7 us and 1.7 us per output here, to guard against a
    destruction that cannot come meanwhile: the node's one thread destroys publishers only in
    advertise().
    """

    def __init__(self, node, outputs, quantities):
        """Advertise outputs; quantities: the names (QUANTITIES, ...) of publish()'s values."""
        self._node, self._quantities = node, quantities
        self._by_topic = {}
        self.advertise(outputs)

    def advertise(self, outputs):
        """Publish exactly these outputs from now: create the new, destroy the dropped ones."""
        kept = {output.topic for output in outputs}
        for topic, publisher in self._by_topic.items():
            if topic not in kept:
                self._node.destroy_publisher(publisher)
        self._by_topic = {output.topic: self._by_topic.get(output.topic) or
                          self._node.create_publisher(message_class(output), output.topic,
                                                      OUTPUT_QOS)
                          for output in outputs}
        self.outputs = tuple(outputs)
        self._frame_id = self._encoders = None
        # Nothing is written or read until refresh() has counted the new publishers' readers.
        self._subscribed, self.read = (), frozenset()

    @property
    def publishers(self):
        """Return the publishers, in the order of the outputs."""
        return tuple(self._by_topic.values())

    def refresh(self, frame_id, now_ns):
        """
        Make ready to publish an input in frame_id; set read to what the subscribed outputs read.

        now_ns: time.monotonic_ns() of the input, for the subscriber counts' period. read: the
        names, of the quantities given to __init__, that the subscribed outputs are filled from.
        """
        if frame_id != self._frame_id:
            # Per output: its publisher's handle, its encoder's encode for frame_id and the
            # positions of its quantities.
            self._encoders = tuple(
                (self._by_topic[output.topic].handle,
                 MESSAGE_TYPES[output.msgtype].encoder(frame_id),
                 quantity_indices(output, self._quantities))
                for output in self.outputs)
            self._frame_id = frame_id
            self._counted_ns = None
        if self._counted_ns is None or now_ns - self._counted_ns >= SUBSCRIBER_COUNT_PERIOD_NS:
            # Nobody to read an output (a recorder is a subscriber too): skip its encoding and
            # write until the next count.
            self._subscribed = tuple(encoder for encoder in self._encoders
                                     if encoder[0].get_subscription_count() > 0)
            self.read = frozenset(self._quantities[index] for _, _, indices in self._subscribed
                                  for index in indices)
            self._counted_ns = now_ns

    def publish(self, sec, nanosec, values):
        """Publish every subscribed output of values (over quantities), as the last refresh()."""
        for handle, encode, indices in self._subscribed:
            handle.publish_raw(encode(sec, nanosec, values, indices))


class SteeringNode(Node):
    """
    A node of one parameter table that solves every steering input it receives.

    Subclasses set TABLE (a parameters.ParameterTable whose parameters include frame_id,
    steering_joint, tyre_wrench_timeout, marker_rate, wheel_width, diagnostics_period,
    input_timeout, input_qos, executor and robot_description), URDF_DOOR (how its geometry
    comes from a URDF: geometry_source.WHEEL_DOOR, AXLE_DOOR) and IGNORED (the causes of ignored
    inputs they count, diagnostics.IGNORE_CAUSES or more) and implement _configure,
    _create_interfaces, _angle_input, _publish, _new_marker_array, _fill_markers,
    _angle_description, _model_description and _status_values; and, to broadcast on /tf,
    _tf_frames, _tf_transforms and _tf_problem. Inputs come to _publish only while there is a
    geometry (from the robot_description topic, none before its first message).
    CONTACT_FRAMES names the parameters of each wheel's contact frame (publish_contact_frames,
    in the order of URDF_DOOR.wheels); TABLE also has publish_joint_states and
    publish_contact_frames, and the joint names of URDF_DOOR.joint_names.
    """

    TABLE = URDF_DOOR = None
    IGNORED = IGNORE_CAUSES
    CONTACT_FRAMES = ()

    def __init__(self):
        super().__init__(self.TABLE.node_name)
        guard_clock_topic(self)
        self._specs = self.TABLE.specs
        # Accepted parameter values; the callback checks new ones against them and the specs.
        self._values = dict(self.TABLE.defaults)
        self._input_subscription = self._outputs = None
        # (topic, AngleInput) of the angle input without steering_joint, set by _subscribe_input.
        self._angle_source = None
        # Per tyre wrench topic, its last valid message: (force, torque, receipt time on the
        # node clock, ns), or None.
        self._wrenches = {}
        # True while the parameters are declared, one at a time: each is checked against its spec
        # alone, and the geometry and TF frames of them all once they are declared.
        self._declaring = True
        # False until started: changes after are logged and re-time timers.
        self._running = False
        # Counted per message for /diagnostics (totals), read by its timer.
        self._accepted = 0
        self._ignored = dict.fromkeys(self.IGNORED, 0)
        self._wrenches_ignored = dict.fromkeys(WRENCH_IGNORE_CAUSES, 0)
        # The last valid input on time.monotonic_ns() (cheap), and as the reports place it on
        # the node clock.
        self._last_input_steady_ns = self._last_input_ns = None
        # The input being solved, on time.monotonic_ns().
        self._input_steady_ns = None
        # The node clock's last jump back: when it landed (ns, 0 before any) and, until the
        # next report names it, by how much (ns, negative).
        self._jumped_to_ns, self._unreported_jump_ns = 0, None
        # (geometry, state, stamp) of the latest valid input, and the one the markers last showed.
        self._latest = None
        self._markers_shown = None
        self._marker_subscribers = 0
        self._markers_published = 0
        self._marker_timer = self._diagnostics_timer = None
        # The /tf publisher while the subclass has transforms to broadcast, else None.
        self._tf_publisher = None
        # The joint_states publisher while publish_joint_states is in force, else None; and
        # how the node tells its own messages on joint_states: by their bytes
        # (messages.joint_state_matcher), else, decoded, by their names (as decode_joint_state
        # gives them).
        self._joint_states = self._own_joint_names = self._own_joint_states = None
        self._source = GeometrySource(self, self.TABLE, self.URDF_DOOR, WARNING_THROTTLE_S)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        for spec in self.TABLE.parameters:
            self._declare(spec)
        self._geometry = self._declared_geometry()
        self._source.commit(self._values)
        self._configure(None)
        self._update_tf_publisher()
        self._update_joint_states()

        self._create_interfaces()
        self._subscribe_input()
        self._steady_clock = Clock(clock_type=ClockType.STEADY_TIME)
        self._marker_array = self._new_marker_array()
        self._markers_publisher = self.create_publisher(MarkerArray, MARKERS_TOPIC, LATEST_QOS)
        self._diagnostics_publisher = self.create_publisher(
            DiagnosticArray, DIAGNOSTICS_TOPIC, LATEST_QOS)
        self._last_report, self._last_report_steady_ns = self._tally(), time.monotonic_ns()
        self._waiting_since_ns = self._last_report.time_ns
        self._restart_marker_timer()
        self._restart_diagnostics_timer()
        # Every jump back, however small (a replayed bag starting over), and use_sim_time set
        # or unset at run time.
        self._jump_handle = self.get_clock().create_jump_callback(
            JumpThreshold(min_forward=None, min_backward=Duration(nanoseconds=-1),
                          on_clock_change=True), post_callback=self._on_clock_jump)
        self._running = True
        self.get_logger().info(self._start_up_line())

    def _configure(self, old_values):
        """Derive the subclass's state from self._values; old_values None at start-up."""
        raise NotImplementedError

    def _create_interfaces(self):
        """Create the output publishers and the tyre wrench subscriptions (_subscribe_wrench)."""
        raise NotImplementedError

    def _angle_input(self, values):
        """Return (relative topic, AngleInput) of the input of values without steering_joint."""
        raise NotImplementedError

    def _publish(self, angle, sec, nanosec):
        """Solve the input angle; publish the outputs (_accept); or ignore it, counted."""
        raise NotImplementedError

    def _new_marker_array(self):
        """Return the MarkerArray that _fill_markers fills."""
        raise NotImplementedError

    def _fill_markers(self, latest):
        """Fill self._marker_array with the (geometry, state, (sec, nanosec)) latest."""
        raise NotImplementedError

    def _angle_description(self):
        """Return what the input angle is, with its unit, for the logs."""
        raise NotImplementedError

    def _model_description(self):
        """Return the start-up line's description of the geometry in force."""
        raise NotImplementedError

    def _status_values(self):
        """Return the subclass's own (key, value) pairs of the /diagnostics status."""
        raise NotImplementedError

    def _tf_frames(self, values):
        """Return the (parent, child) frames the node broadcasts on /tf for values; () none."""
        return ()

    def _tf_transforms(self, state):
        """Return the transforms of _tf_frames for a solved state, in their order."""
        return ()

    def _tf_problem(self, values):
        """Return why tf2 would refuse the TF frames of values (naming the parameter), or None."""
        return None

    def _tf_children(self, values):
        """Return (parameter name, child frame) of each wheel's set tf_child_frame."""
        return ()

    def _contact_frames(self, values, urdf):
        """
        Return (knuckle link, contact frame id, what names it) of each wheel of a URDF reading.

        The frame id is the wheel's contact frame parameter, or (empty) its wheel link's name
        with the suffix _contact (tf_frames.default_contact_frame_id).
        """
        frames = []
        for name, wheel in zip(self.CONTACT_FRAMES, self.URDF_DOOR.wheels(urdf)):
            frame = values[name]
            frames.append((wheel.knuckle_link, frame, name) if frame else (
                wheel.knuckle_link, default_contact_frame_id(wheel.wheel_link),
                f'the contact frame of wheel link {wheel.wheel_link!r} ({name} empty)'))
        return tuple(frames)

    def _frames_problem(self, values):
        """Return why values' joint_states or TF frames cannot be published, or None."""
        return (self._joint_states_problem(values) or self._tf_problem(values)
                or self._urdf_frames_problem(values))

    def _joint_states_problem(self, values):
        """
        Return why publish_joint_states cannot publish with values, or None.

        Every joint needs a name (from the URDF, else its parameter), each its own; and the
        input joint steering_joint must be none of them: the node would take its own message
        on joint_states for input.
        """
        if not values['publish_joint_states']:
            return None
        names = self.URDF_DOOR.joint_names
        unnamed = [name for name in names if not values[name]]
        if unnamed and not self._source.selected(values):
            return (f'publish_joint_states needs {" and ".join(unnamed)}: the joint to name in '
                    'joint_states (or a URDF geometry, whose steering joints name them)')
        given = [(name, values[name]) for name in names if values[name]]
        if len(given) == 2 and given[0][1] == given[1][1]:
            return (f'{given[0][0]} and {given[1][0]} are both {given[0][1]!r}: joint_states '
                    'names each joint once')
        joint = values['steering_joint']
        for name, value in given:
            if value == joint:
                return (f'steering_joint {joint!r} is {name}, a joint that publish_joint_states '
                        'publishes on joint_states: the node would take its own message for '
                        'input')
        return None

    def _urdf_frames_problem(self, values):
        """
        Return why values' /tf frames would fight the URDF's or each other, or None.

        publish_contact_frames needs a URDF geometry (the knuckle links to hang the contact
        frames on); no child frame the node publishes (a contact frame, a tf_child_frame, its
        contact frame) may be a link of the URDF, which robot_state_publisher publishes, or
        another of them.
        """
        contact = values['publish_contact_frames']
        if contact and not self._source.selected(values):
            return (f'publish_contact_frames needs a URDF geometry ({self.URDF_DOOR.joints[0]} '
                    'set): its contact frames hang on the knuckle links; without one use '
                    'tf_child_frame')
        if contact:
            for name in self.CONTACT_FRAMES:
                if values[name].startswith('/'):
                    return f"{name} {values[name]!r}: tf2 frame ids cannot start with '/'"
        urdf = self._source.urdf_of(values)
        if urdf is None:
            return None
        frames = []
        for name, child in self._tf_children(values):
            frames += [(name, child),
                       (f'the contact frame of {name} {child!r}', contact_frame_id(child))]
        if contact:
            frames += [(what, frame) for _, frame, what in self._contact_frames(values, urdf)]
        return urdf_frames_problem(self.URDF_DOOR.wheels(urdf)[0].links, frames)

    def _update_joint_states(self):
        """Create, re-name or destroy the joint_states publisher for the values in force."""
        values = self._values
        names = tuple(values[name] for name in self.URDF_DOOR.joint_names)
        if not (values['publish_joint_states'] and all(names)):
            if self._joint_states is not None:
                self._joint_states.destroy()
            self._joint_states = self._own_joint_names = self._own_joint_states = None
            return
        urdf = self._source.urdf
        # q = joint_sign delta in the URDF; without one the joint is taken to point up.
        signs = tuple(wheel.joint_sign for wheel in self.URDF_DOOR.wheels(urdf)) \
            if urdf is not None else (1.0,) * len(names)
        if self._joint_states is None:
            self._joint_states = JointStatePublisher(self, names, signs, OUTPUT_QOS)
        else:
            self._joint_states.set_joints(names, signs)
        self._own_joint_names = [name.encode() for name in names]
        self._own_joint_states = joint_state_matcher(names)

    def _declare(self, spec):
        """Declare one parameter; raise ParameterError naming it if its value is refused."""
        try:
            self.declare_parameter(spec.name, spec.default, parameter_descriptor(spec))
        except (InvalidParameterTypeException, InvalidParameterValueException) as error:
            raise ParameterError(f'invalid parameter {spec.name}, it must be {spec.allowed()}: '
                                 f"{str(error).removesuffix(': ' + spec.name)}") from None

    def _declared_geometry(self):
        """
        Return the geometry of the declared values, the URDF's derived ones set; None: none yet.

        Raises ParameterError if they give none. Values given for derived ones (a params file
        of every parameter) give way to the URDF's, with a warning naming them.
        """
        try:
            self._source.set_declared(self._values, self._parameter_overrides)
            self._declaring = False
            geometry = self._source.build(self._values)
        except ParameterError as error:
            raise ParameterError(f'invalid parameters: {error}') from None
        reason = self._frames_problem(self._values)
        if reason:
            raise ParameterError(f'invalid parameters: {reason}')
        return geometry

    def set_parameters_atomically(self, parameter_list):
        """
        Set parameters all or none; both parameter services come here.

        A value of the wrong type is refused with a reason that names the parameter, which
        rclpy's own reason ('Wrong parameter type, ...') does not.
        """
        for parameter in parameter_list:
            spec = self._specs.get(parameter.name)
            if spec is not None and (
                    parameter.type_ != Parameter.Type.from_parameter_value(spec.default)):
                return SetParametersResult(
                    successful=False, reason=f'{spec.name} must be {spec.allowed()}, got '
                                             f'{parameter.type_.name} {parameter.value!r}')
        return super().set_parameters_atomically(parameter_list)

    def _on_set_parameters(self, parameters):
        """Accept the new values only if each one and the geometry they give are valid."""
        values = dict(self._values)
        for parameter in parameters:
            spec = self._specs.get(parameter.name)
            if spec is None:
                continue
            # rclpy passes a double array as an array.array('d'); keep it as a list.
            value = list(parameter.value) if spec.length else parameter.value
            reason = spec.reason_to_reject(value)
            if reason:
                return SetParametersResult(successful=False, reason=reason)
            values[parameter.name] = value
        if self._declaring:
            self._values = values
            return SetParametersResult(successful=True)
        try:
            geometry = self._source.build(values, [parameter.name for parameter in parameters])
        except ParameterError as error:
            return SetParametersResult(successful=False, reason=str(error))
        reason = self._frames_problem(values)
        if reason:
            return SetParametersResult(successful=False, reason=reason)
        old_values = self._values
        self._values, self._geometry = values, geometry
        self._source.commit(values)
        self._configure(old_values)
        self._update_tf_publisher()
        self._update_joint_states()
        if self._input_subscription is not None and (
                self._input_source(values) != self._input_source(old_values)):
            old_input = self._input_subscription.topic_name
            self._subscribe_input()
            self.get_logger().info(
                f're-subscribed: input {self._input_description()}, was {old_input}')
        if self._running:
            self._apply_changes(old_values, values)
        return SetParametersResult(successful=True)

    def _apply_changes(self, old_values, values):
        """Log the accepted changes of parameters in one line; re-time the changed timers."""
        changed = [name for name in self._specs if values[name] != old_values[name]]
        if not changed:
            return
        self.get_logger().info('parameters changed: ' + ', '.join(
            f'{name} {describe_value(self._specs[name], old_values[name])} -> '
            f'{describe_value(self._specs[name], values[name])}' for name in changed))
        if 'marker_rate' in changed:
            self._restart_marker_timer()
        if 'diagnostics_period' in changed:
            self._restart_diagnostics_timer()
        # Draw the markers again with the new wheel_width, frame_id or geometry.
        self._markers_shown = None

    def _update_tf_publisher(self):
        """Create, re-frame or destroy the /tf publisher for the frames of the values."""
        frames = self._tf_frames(self._values)
        if not frames:
            if self._tf_publisher is not None:
                self._tf_publisher.destroy()
                self._tf_publisher = None
        elif self._tf_publisher is None:
            self._tf_publisher = TfPublisher(self, frames)
        elif frames != self._tf_publisher.frames:
            self._tf_publisher.set_frames(frames)

    def _restart_marker_timer(self):
        """(Re-)create the markers timer at marker_rate Hz; none for 0."""
        rate = self._values['marker_rate']
        self._marker_timer = self._restarted_timer(
            self._marker_timer, 1.0 / rate if rate > 0.0 else 0.0, self._publish_markers)

    def _restart_diagnostics_timer(self):
        """(Re-)create the diagnostics timer every diagnostics_period s; none for 0."""
        self._diagnostics_timer = self._restarted_timer(
            self._diagnostics_timer, self._values['diagnostics_period'],
            self._report_diagnostics)

    def _restarted_timer(self, timer, period, callback):
        """
        Destroy timer (or None); return a steady-clock timer of period s, None for 0.

        A period beyond LONGEST_TIMER_PERIOD_S (a marker_rate below 1.1e-10 Hz) is timed as
        that: rclpy's timers hold int64 nanoseconds. One below SHORTEST_TIMER_PERIOD_S (a
        diagnostics_period below 1 ms) is timed as that.
        """
        if timer is not None:
            self.destroy_timer(timer)
        if period > 0.0:
            return self.create_timer(
                min(max(period, SHORTEST_TIMER_PERIOD_S), LONGEST_TIMER_PERIOD_S), callback,
                clock=self._steady_clock)
        return None

    def _start_up_line(self):
        """Return the start-up log line: geometry with units, input, outputs."""
        outputs = ', '.join(publisher.topic_name for publisher in self._outputs.publishers)
        marker_rate, period = self._values['marker_rate'], self._values['diagnostics_period']
        markers = (f'{self._markers_publisher.topic_name} (at most {marker_rate!r} Hz, while '
                   f'subscribed)' if marker_rate > 0.0 else 'no markers (marker_rate 0)')
        diagnostics = (f'{DIAGNOSTICS_TOPIC} (every {period!r} s)' if period > 0.0
                       else 'no diagnostics (diagnostics_period 0)')
        if self._joint_states is not None:
            outputs += (f', {self._joint_states.topic_name} (' + ', '.join(
                map(repr, self._joint_states.names)) + ')')
        if self._tf_publisher is not None:
            outputs += f', {TF_TOPIC} (' + ', '.join(
                f'{parent} -> {child}' for parent, child in self._tf_publisher.frames) + ')'
        model = (self._model_description() if self._geometry is not None
                 else 'inputs are ignored until one arrives')
        return (f'started: geometry from the {self._source.description(self._values)}: {model}; '
                f'input {self._input_description()}; outputs in frame '
                f'{self._values["frame_id"]!r}: {outputs} per input, {markers}, {diagnostics}')

    def _input_source(self, values):
        """Return (topic, AngleInput) of the input of values; (joint_states, None) for a joint."""
        return (JOINT_STATES_TOPIC, None) if values['steering_joint'] \
            else self._angle_input(values)

    def _input_description(self):
        """Return the input topic, its type and what it carries, for the logs."""
        topic = self._input_subscription.topic_name
        joint = self._values['steering_joint']
        if joint:
            return (f'{topic} ({JOINT_STATES_TYPE}, the position of joint {joint!r}: '
                    f'{self._angle_description()})')
        return f'{topic} ({self._angle_source[1].type_name}: {self._angle_description()})'

    def _subscribe_input(self):
        """(Re-)create the input subscription: the angle input, or joint_states for a joint."""
        if self._input_subscription is not None:
            self.destroy_subscription(self._input_subscription)
        qos = input_qos(self._values['input_qos'])
        self._angle_source = topic, angle_input = self._angle_input(self._values)
        if self._values['steering_joint']:
            self._input_subscription = self.create_subscription(
                JointState, JOINT_STATES_TOPIC, self._on_joint_state, qos, raw=True)
        else:
            self._input_subscription = self.create_subscription(
                angle_input.message_class, topic, self._on_steering_angle, qos, raw=True)

    def _input_type(self):
        """Return the message type of the input subscription."""
        return JOINT_STATES_TYPE if self._values['steering_joint'] \
            else self._angle_source[1].type_name

    def _ignore_malformed(self, topic, data):
        """Count and report serialised bytes on an input topic that are no message."""
        self.get_logger().warning(
            f'ignoring {len(data)} bytes on {topic} that are no message of its type',
            throttle_duration_sec=WARNING_THROTTLE_S)
        self._ignored[MALFORMED] += 1

    def _ignore_unreachable(self, cause, angle, reach, owner):
        """Count and report an input angle ('road-wheel angle 0.9') beyond owner's reach (rad)."""
        self._ignored[cause] += 1
        low, high = reach
        self.get_logger().warning(
            f'ignoring {angle} rad: beyond the reach [{low:.6g}, {high:.6g}] rad of the {owner} '
            f'in force', throttle_duration_sec=WARNING_THROTTLE_S)

    def _publish_stamped(self, angle, sec, nanosec):
        """_publish the input angle at its header stamp, or at the node clock for (0, 0)."""
        if self._geometry is None:
            self._ignored[NO_GEOMETRY] += 1
            self._source.warn_without_geometry(self._values)
            return
        if sec == 0 and nanosec == 0:
            sec, nanosec = divmod(self.get_clock().now().nanoseconds, 10**9)
        self._input_steady_ns = time.monotonic_ns()
        self._outputs.refresh(self._values['frame_id'], self._input_steady_ns)
        self._publish(angle, sec, nanosec)

    def _on_steering_angle(self, data):
        topic, angle_input = self._angle_source
        decoded = angle_input.decode(data)
        if decoded is None:
            self._ignore_malformed(topic, data)
            return
        sec, nanosec, angle = decoded
        if not math.isfinite(angle):
            self.get_logger().warning(
                f'ignoring non-finite steering angle {angle} on {topic}',
                throttle_duration_sec=WARNING_THROTTLE_S)
            self._ignored[NON_FINITE_ANGLE] += 1
            return
        self._publish_stamped(angle, sec, nanosec)

    def _on_joint_state(self, data):
        own = self._own_joint_states
        if own is not None and own(data):
            return      # the node's own joint_states (publish_joint_states), not an input
        decoded = decode_joint_state(data)
        if decoded is None:
            self._ignore_malformed(JOINT_STATES_TOPIC, data)
            return
        sec, nanosec, names, positions = decoded
        joint = self._values['steering_joint']
        if len(names) != len(positions):
            self.get_logger().warning(
                f'ignoring a {JOINT_STATES_TOPIC} message with {len(names)} names but '
                f'{len(positions)} positions', throttle_duration_sec=WARNING_THROTTLE_S)
            self._ignored[LENGTH_MISMATCH] += 1
            return
        encoded = joint.encode()
        if encoded not in names:
            if names == self._own_joint_names:
                return      # the node's own joint_states (publish_joint_states), not an input
            self.get_logger().warning(
                f'ignoring a {JOINT_STATES_TOPIC} message without joint {joint!r}',
                throttle_duration_sec=WARNING_THROTTLE_S)
            self._ignored[JOINT_ABSENT] += 1
            return
        delta = positions[names.index(encoded)]
        if not math.isfinite(delta):
            self.get_logger().warning(
                f'ignoring non-finite position {delta} of joint {joint!r}',
                throttle_duration_sec=WARNING_THROTTLE_S)
            self._ignored[NON_FINITE_POSITION] += 1
            return
        self._publish_stamped(delta, sec, nanosec)

    def _subscribe_wrench(self, topic):
        """Subscribe to tyre wrenches on topic, raw, read by _wrench_in_force(topic, ...)."""
        self._wrenches[topic] = None
        self.create_subscription(WrenchStamped, topic, partial(self._on_tyre_wrench, topic),
                                 WRENCH_QOS, raw=True)

    def _on_tyre_wrench(self, topic, data):
        decoded = decode_wrench_stamped(data)
        if decoded is None:
            # A line of its own: throttled apart from the steering input's (_ignore_malformed).
            self.get_logger().warning(
                f'ignoring {len(data)} bytes on {topic} that are no tyre wrench '
                f'({TYRE_WRENCH_TYPE})', throttle_duration_sec=WARNING_THROTTLE_S)
            self._wrenches_ignored[MALFORMED] += 1
            return
        message_frame_id, force, torque = decoded
        frame_id = self._values['frame_id']
        if message_frame_id not in (b'', frame_id.encode()):
            self.get_logger().warning(
                f'ignoring a {topic} in frame {message_frame_id.decode(errors="replace")!r}: it '
                f'must be in frame_id {frame_id!r} (or have an empty frame_id)',
                throttle_duration_sec=WARNING_THROTTLE_S)
            self._wrenches_ignored[WRONG_FRAME] += 1
            return
        if not all(map(math.isfinite, force + torque)):
            self.get_logger().warning(
                f'ignoring a {topic} with a non-finite component: force {force}, torque '
                f'{torque}', throttle_duration_sec=WARNING_THROTTLE_S)
            self._wrenches_ignored[NON_FINITE_COMPONENT] += 1
            return
        self._wrenches[topic] = (force, torque, self.get_clock().now().nanoseconds)

    def _wrench_in_force(self, topic, static_force):
        """
        Return (force, torque) for the kingpin moment: topic's tyre wrench, or static_force.

        A wrench received "in the future", after the node clock jumped back, is dropped.
        """
        wrench = self._wrenches[topic]
        if wrench is not None:
            force, torque, received_ns = wrench
            timeout = self._values['tyre_wrench_timeout']
            age = self.get_clock().now().nanoseconds - received_ns
            if age >= 0 and (timeout == 0.0 or age <= timeout * 1e9):
                return force, torque
            self._wrenches[topic] = None
        return static_force, None

    def _on_clock_jump(self, jump):
        """
        After the node clock jumped back, or changed (use_sim_time set or unset): start over.

        A jump back drops the tyre wrenches received after it, a change every one (their times
        are on the other clock); the input ages restart from here (on sim time before any
        /clock: from the clock's start). The next report names a jump back, and gives no rate
        across either.
        """
        now_ns = self.get_clock().now().nanoseconds
        changed = jump.clock_change in (ClockChange.ROS_TIME_ACTIVATED,
                                        ClockChange.ROS_TIME_DEACTIVATED)
        dropped = [topic for topic, wrench in self._wrenches.items()
                   if wrench is not None and (changed or wrench[2] > now_ns)]
        for topic in dropped:
            self._wrenches[topic] = None
        self._jumped_to_ns = self._waiting_since_ns = now_ns
        if self._last_input_ns is not None:
            self._last_input_ns = (now_ns or None) if changed else now_ns
        if changed:
            self._last_report = self._last_report._replace(time_ns=0)
            clock = ('sim time (/clock)' if jump.clock_change == ClockChange.ROS_TIME_ACTIVATED
                     else 'system time')
            event, received = f'the node clock is now {clock}, at {now_ns / 1e9:.9g} s', ''
        else:
            self._unreported_jump_ns = jump.delta.nanoseconds
            event = (f'the node clock jumped back {-jump.delta.nanoseconds / 1e9:.9g} s, to '
                     f'{now_ns / 1e9:.9g} s')
            received = ' received after it'
        self.get_logger().info(
            f'{event}: ' + ''.join(f'dropped the tyre wrench on {topic}{received}; '
                                   for topic in dropped)
            + 'input ages restart from here')

    def _accept(self, geometry, state, sec, nanosec, values, deltas):
        """
        Publish the outputs of values (a solved input); keep it for the timers and count it.

        state: what the subclass's _fill_markers and _tf_transforms take (its solved state);
        deltas: each wheel's steering angle delta, rad, for joint_states.
        """
        self._outputs.publish(sec, nanosec, values)
        if self._joint_states is not None:
            self._joint_states.publish(sec, nanosec, deltas)
        if self._tf_publisher is not None:
            # With or without subscribers, as a TransformBroadcaster: TF listeners join late.
            self._tf_publisher.publish(sec, nanosec, self._tf_transforms(state))
        # For the timers: the markers' latest state, the count and time of valid inputs.
        self._latest = (geometry, state, (sec, nanosec))
        self._accepted += 1
        self._last_input_steady_ns = self._input_steady_ns

    def _publish_markers(self):
        """Publish the markers of the latest state if someone subscribes and it is not shown."""
        subscribers = self._markers_publisher.get_subscription_count()
        latest = self._latest
        # A new subscriber gets the markers shown already; the others get them when they change.
        if latest is None or subscribers == 0 or (
                latest is self._markers_shown and subscribers <= self._marker_subscribers):
            self._marker_subscribers = subscribers
            return
        self._fill_markers(latest)
        self._markers_publisher.publish(self._marker_array)
        self._markers_shown, self._marker_subscribers = latest, subscribers
        self._markers_published += 1

    def _marker_stamp(self, latest):
        """Return the header stamp and frame_id of the markers of latest."""
        sec, nanosec = latest[2]
        return Time(sec=sec, nanosec=nanosec), self._values['frame_id']

    def _tally(self):
        """Return the diagnostics.Tally of the input counters now."""
        return Tally(self.get_clock().now().nanoseconds, self._accepted,
                     tuple(self._ignored.values()), tuple(self._wrenches_ignored.values()))

    def _report_diagnostics(self):
        """Publish the status of the steering input on /diagnostics."""
        now, steady_ns = self._tally(), time.monotonic_ns()
        before, before_steady_ns = self._last_report, self._last_report_steady_ns
        clock_running = now.time_ns > 0
        jump_ns, self._unreported_jump_ns = self._unreported_jump_ns, None
        if jump_ns is not None:
            # The period spans a jump back: no rate over it.
            before = before._replace(time_ns=0)
        if self._waiting_since_ns == 0:
            # use_sim_time: the wait for a first input starts with the clock.
            self._waiting_since_ns = now.time_ns
        if now.accepted != before.accepted:
            # The last input came since the report before.
            self._last_input_ns = last_input_time(
                now.time_ns, before.time_ns, steady_ns, before_steady_ns,
                self._last_input_steady_ns, self._jumped_to_ns)
        level, message, values = input_status(
            now, before, self._last_input_ns, self._waiting_since_ns,
            self._values['input_timeout'], clock_running,
            None if jump_ns is None else jump_ns / 1e9, self.IGNORED)
        self._last_report, self._last_report_steady_ns = now, steady_ns
        values = ([('node', self.get_fully_qualified_name()),
                   ('input topic', self._input_subscription.topic_name),
                   ('input type', self._input_type()),
                   ('steering joint', self._values['steering_joint'])]
                  + values
                  + self._source.status_values(self._values)
                  + (self._status_values() if self._geometry is not None else [])
                  + [('markers published', str(self._markers_published))])
        status = DiagnosticStatus(
            level=DIAGNOSTIC_LEVELS[level], name=f'{self.get_name()}: {DIAGNOSTICS_TASK}',
            message=message, hardware_id=self._values['frame_id'],
            values=[KeyValue(key=key, value=value) for key, value in values])
        array = DiagnosticArray(status=[status])
        array.header.stamp = Time(sec=now.time_ns // 10**9, nanosec=now.time_ns % 10**9)
        self._diagnostics_publisher.publish(array)


class StopRequest:
    """
    Whether SIGINT or SIGTERM asked the node to stop: set by the signal handlers, read by spin().

    The handlers only set the flag. A Python signal handler runs between two bytecodes of
    whatever the main thread runs, under a callback too; rclpy.try_shutdown() there waits for
    the Context's lock, which never comes if the handler interrupted the Context's own ok()
    (the node hung on 1 to 3 stops in 20 under load, on either executor: bench/stops.py).
    spin() returns at its next wake-up, and main() shuts rclpy down outside any callback.
    """

    def __init__(self):
        self.requested = False

    def install(self):
        """
        Handle SIGINT and SIGTERM by setting the flag, without raising KeyboardInterrupt.

        A KeyboardInterrupt from rclpy's own handler can land in Python code that the
        EventsExecutor calls from C++ (an event handler's __exit__), where it cannot propagate:
        the process then aborts (SIGABRT) instead of exiting 0.
        """
        for signal_number in (signal.SIGINT, signal.SIGTERM):
            signal.signal(signal_number, self._on_signal)

    def _on_signal(self, signal_number, frame):
        self.requested = True


def spin(node, executor_name, stop):
    """
    Run node's callbacks on the named executor (parameter executor) until stop is requested.

    'events' is rclpy.experimental.EventsExecutor, 'single_threaded' rclpy's
    SingleThreadedExecutor, both driven by spin_once(timeout): the EventsExecutor's spin()
    busy-loops without running callbacks in this rclpy. spin_once returns after each callback,
    or after SPIN_TIMEOUT_S on an idle node, so a stop ends the spin within that time.
    """
    executor_class = SingleThreadedExecutor if executor_name == 'single_threaded' \
        else EventsExecutor
    executor = executor_class(context=node.context)
    executor.add_node(node)
    try:
        while not stop.requested:
            executor.spin_once(timeout_sec=SPIN_TIMEOUT_S)
    finally:
        executor.shutdown()


def init_quietly(args):
    """
    Call rclpy.init(args=args), holding back what rcl logs to stderr meanwhile.

    On success what was held back is written out; on failure (rclpy's RCLError, a RuntimeError:
    unparsable ROS arguments or params file) it is dropped, since rcl's '[ERROR] ... Failed to
    parse global arguments' only precedes the error that the exception carries.
    """
    sys.stderr.flush()
    with tempfile.TemporaryFile() as held:
        stderr = os.dup(2)
        os.dup2(held.fileno(), 2)
        try:
            rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
        finally:
            os.dup2(stderr, 2)
            os.close(stderr)
        held.seek(0)
        os.write(2, held.read())


def main(args, node_class, program):
    """
    Run the node until SIGINT or SIGTERM (exit 0); unusable arguments or parameters exit 1.

    node_class is any Node with the read-only parameter executor (the benchmark's relay is one);
    program names it in error messages, which are one line each.
    """
    stop = StopRequest()
    stop.install()
    try:
        init_quietly(args)
    except RuntimeError as error:
        print(f'{program}: cannot start: {" ".join(str(error).split())}', file=sys.stderr)
        return 1
    node = None
    try:
        node = node_class()
        spin(node, node.get_parameter('executor').value, stop)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except ParameterError as error:
        print(f'{program}: {error}', file=sys.stderr)
        return 1
    except (InvalidParameterTypeException, InvalidParameterValueException) as error:
        # rclpy's own parameters (use_sim_time, ...), declared by Node.__init__.
        print(f'{program}: {error}', file=sys.stderr)
        return 1
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
