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
Test helpers: a node in its own process, and a client node in the test process.

The node is steer_tyre_node (WHEEL) unless a test passes subject=AXLE (steer_axle_node).

Typical use::

    with NodeProcess(parameters={'wheel_radius': 0.35}) as process, RosClient() as client:
        client.wait_for_node(process)
        client.publish_angle(0.1)
        (outputs,) = client.collect(1)
        assert process.stop() == 0

Run under test/conftest.py, which puts DDS on a private domain on this machine; the node
processes inherit that environment.
"""

import signal
import subprocess
import tempfile
import time
from typing import NamedTuple

from ackermann_msgs.msg import AckermannDriveStamped
from geometry_msgs.msg import WrenchStamped
from rcl_interfaces.srv import DescribeParameters
from rcl_interfaces.srv import GetParameters
from rcl_interfaces.srv import SetParameters
from rcl_interfaces.srv import SetParametersAtomically
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.parameter import parameter_value_to_python
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64
from steer_tyre_kinematics.axle_node import advertised_outputs
from steer_tyre_kinematics.files import find_executable
from steer_tyre_kinematics.interface import ACKERMANN_CMD_TOPIC
from steer_tyre_kinematics.interface import AXLE_TYRE_WRENCH_TOPICS
from steer_tyre_kinematics.interface import BICYCLE_ANGLE_CMD_TOPIC
from steer_tyre_kinematics.interface import JOINT_STATES_TOPIC
from steer_tyre_kinematics.interface import OUTPUTS
from steer_tyre_kinematics.interface import STEERING_ANGLE_TOPIC
from steer_tyre_kinematics.interface import STEERING_WHEEL_ANGLE_TOPIC
from steer_tyre_kinematics.interface import TYRE_WRENCH_TOPIC
from steer_tyre_kinematics.messages import message_class
from steer_tyre_kinematics.parameters import AXLE_TABLE
from steer_tyre_kinematics.parameters import WHEEL_TABLE

# Generous, for 2 shared cores: a node process takes about 1 s to start when the machine is idle.
START_TIMEOUT_S = 20.0
# A bound on every wait for an answer or a log line, never a measure: generous, so that a slower
# or loaded machine fails no test by it (a wait ends at its event).
REPLY_TIMEOUT_S = 30.0
# A service call is sent again if it has no answer after this many seconds.
RESEND_S = 1.0
# wait_for_node: probe every PROBE_INTERVAL_S; after an answer, drop those arriving in
# PROBE_SETTLE_S.
PROBE_INTERVAL_S = 0.25
PROBE_SETTLE_S = 0.2


class Subject(NamedTuple):
    """A node under test: its executable, parameter table, inputs and outputs."""

    program: str
    table: object
    """parameters.ParameterTable: node name, specs, defaults, build."""
    angle_topics: tuple
    """Float64 input topics, the one of the default input first."""
    wrench_topics: tuple
    outputs: object
    """{parameter name: value} -> the rows of the outputs table it publishes."""
    ackermann_topic: str = ''
    """The AckermannDriveStamped input topic (parameter input ackermann), '' for none."""

    @property
    def node_name(self):
        """Return the node's name."""
        return self.table.node_name

    def angle_topic(self, values):
        """Return the Float64 input topic the node reads with parameter values."""
        return self.angle_topics[values.get('input') == 'bicycle']


WHEEL = Subject('steer_tyre_node', WHEEL_TABLE, (STEERING_ANGLE_TOPIC,), (TYRE_WRENCH_TOPIC,),
                lambda values: OUTPUTS)
AXLE = Subject('steer_axle_node', AXLE_TABLE,
               (STEERING_WHEEL_ANGLE_TOPIC, BICYCLE_ANGLE_CMD_TOPIC), AXLE_TYRE_WRENCH_TOPICS,
               lambda values: advertised_outputs(values, values['linkage']), ACKERMANN_CMD_TOPIC)


def node_command(parameters=None, namespace=None, ros_args=(), executable=None, subject=WHEEL):
    """
    Return the argv of the subject's node (the one at path executable, if given).

    parameters: {name: value} given as ``-p name:=value`` (values as YAML: repr of floats,
    strings as they are). namespace: e.g. '/front_left', given as ``-r __ns:=...``.
    ros_args: further ROS arguments, e.g. ('--params-file', path) or ('-r', 'a:=b').
    """
    arguments = []
    if namespace:
        arguments += ['-r', f'__ns:={namespace}']
    for name, value in (parameters or {}).items():
        arguments += ['-p', f'{name}:={value!r}' if not isinstance(value, str)
                      else f'{name}:={value}']
    arguments += list(ros_args)
    command = [executable or find_executable(subject.program)]
    return command + ['--ros-args'] + arguments if arguments else command


def run_node(parameters=None, namespace=None, ros_args=(), timeout=START_TIMEOUT_S,
             subject=WHEEL):
    """Run the subject's node to its end (for start-up failures); return the CompletedProcess."""
    return subprocess.run(node_command(parameters, namespace, ros_args, subject=subject),
                          capture_output=True, text=True, timeout=timeout)


class NodeProcess:
    """
    The subject's node (steer_tyre_node) running in its own process, started on construction.

    Its stdout and stderr go to temporary files, read with stdout() and stderr(). stop() ends
    it with a signal and returns the exit code; leaving a ``with`` block kills it if it still
    runs.
    """

    def __init__(self, parameters=None, namespace=None, ros_args=(), executable=None, env=None,
                 subject=WHEEL):
        self.namespace, self.subject = namespace or '/', subject
        self.command = node_command(parameters, namespace, ros_args, executable, subject)
        self._stdout = tempfile.TemporaryFile(mode='w+', encoding='utf-8')
        self._stderr = tempfile.TemporaryFile(mode='w+', encoding='utf-8')
        self.process = subprocess.Popen(self.command, stdout=self._stdout, stderr=self._stderr,
                                        env=env)

    def __enter__(self):
        return self

    def __exit__(self, *exc_info):
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait()
        self._stdout.close()
        self._stderr.close()

    @property
    def returncode(self):
        """Return the exit code, or None while the process runs."""
        return self.process.poll()

    def stdout(self):
        """Return what the node wrote to stdout so far."""
        return self._read(self._stdout)

    def stderr(self):
        """Return what the node wrote to stderr so far (its log lines go here)."""
        return self._read(self._stderr)

    @staticmethod
    def _read(stream):
        stream.flush()
        stream.seek(0)
        return stream.read()

    def stop(self, signal_number=signal.SIGINT, timeout=10.0):
        """Send the signal (SIGINT by default), wait for the exit and return its code."""
        if self.process.poll() is None:
            self.process.send_signal(signal_number)
        return self.process.wait(timeout=timeout)

    def wait_for_output(self, text, timeout=REPLY_TIMEOUT_S):
        """Wait until text appears on the node's stdout or stderr; return whether it did."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if text in self.stderr() or text in self.stdout():
                return True
            time.sleep(0.05)
        return False


# The messages the node publishes for one input, a field per entry of interface.OUTPUTS.
WheelOutputs = NamedTuple('WheelOutputs', [(output.topic, message_class(output))
                                           for output in OUTPUTS])


class RosClient:
    """
    A client node in the test process, in the node's namespace, on its own rclpy Context.

    It publishes the subject's inputs (steering_angle, or steering_wheel_angle,
    bicycle_angle_cmd and ackermann_cmd; joint_states; the tyre wrenches), buffers the outputs
    that the node publishes with parameters (over the table's defaults; subscribe_outputs()
    changes them) in arrival order, each read with a history of output_depth, and calls the
    node's parameter services. Every wait spins a SingleThreadedExecutor. ``node`` is the rclpy
    Node, for anything else (graph queries, more publishers).
    """

    def __init__(self, namespace='/', node_name='steer_tyre_test_client', subject=WHEEL,
                 parameters=None, output_depth=100):
        self.context = Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(node_name, namespace=namespace, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.subject = subject
        self._output_depth = output_depth
        qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
        self.angle_publishers = {topic: self.node.create_publisher(Float64, topic, qos)
                                 for topic in subject.angle_topics}
        self.angle_publisher = self.angle_publishers[subject.angle_topics[0]]
        self.ackermann_publisher = self.node.create_publisher(
            AckermannDriveStamped, subject.ackermann_topic, qos) if subject.ackermann_topic \
            else None
        self.joint_state_publisher = self.node.create_publisher(
            JointState, JOINT_STATES_TOPIC, qos)
        self.wrench_publishers = {topic: self.node.create_publisher(WrenchStamped, topic, qos)
                                  for topic in subject.wrench_topics}
        self.wrench_publisher = self.wrench_publishers[subject.wrench_topics[0]]
        self._received, self._subscriptions = {}, []
        self.subscribe_outputs(dict(subject.table.defaults, **(parameters or {})))
        node_path = '/'.join((namespace.rstrip('/'), subject.node_name))
        self.node_path = node_path if node_path.startswith('/') else '/' + node_path
        self._set_parameters = self.node.create_client(
            SetParameters, f'{self.node_path}/set_parameters')
        self._set_parameters_atomically = self.node.create_client(
            SetParametersAtomically, f'{self.node_path}/set_parameters_atomically')
        self._get_parameters = self.node.create_client(
            GetParameters, f'{self.node_path}/get_parameters')
        self._describe_parameters = self.node.create_client(
            DescribeParameters, f'{self.node_path}/describe_parameters')

    def __enter__(self):
        return self

    def __exit__(self, *exc_info):
        self.close()

    def subscribe_outputs(self, values):
        """
        (Re-)subscribe to the outputs the node publishes with parameter values, if others.

        Return whether it did (then wait_for_node() before asking).
        """
        outputs = tuple(self.subject.outputs(values))
        if self._subscriptions and outputs == self.outputs:
            return False
        for subscription in self._subscriptions:
            self.node.destroy_subscription(subscription)
        qos = QoSProfile(depth=self._output_depth, reliability=ReliabilityPolicy.RELIABLE)
        self.outputs = outputs
        self._received = {output.topic: [] for output in self.outputs}
        self._subscriptions = [
            self.node.create_subscription(message_class(output), output.topic,
                                          self._received[output.topic].append, qos)
            for output in self.outputs]
        return True

    def close(self):
        """Destroy the client node and shut its context down."""
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)

    def spin_for(self, seconds):
        """Process callbacks for this many seconds."""
        self.spin_until(lambda: False, seconds)

    def wait_for_wrench_subscriptions(self, timeout=10.0):
        """Return whether the node subscribes to each of our tyre-wrench topics in timeout s."""
        return self.spin_until(lambda: all(publisher.get_subscription_count() > 0
                                           for publisher in self.wrench_publishers.values()),
                               timeout)

    def spin_until(self, condition, timeout):
        """Process callbacks until condition() holds or timeout s pass; return whether it held."""
        deadline = time.monotonic() + timeout
        while not condition():
            remaining = deadline - time.monotonic()
            if remaining <= 0.0:
                return False
            self.executor.spin_once(timeout_sec=min(remaining, 0.05))
        return True

    def wait_for_node(self, process=None, timeout=START_TIMEOUT_S, probe=True):
        """
        Wait until the node is discovered and, with probe, answers.

        Discovered: its parameter services answer and its outputs and the input its
        steering_joint parameter selects are matched with ours. A match seen from this side
        does not prove the node has matched us too, so probe then publishes steering angle 0
        (on the selected input) until an answer comes, waits PROBE_SETTLE_S for late answers
        and drops them all. process: a NodeProcess whose exit ends the wait. Raises
        RuntimeError, with the node's stderr, if the node exits or does not answer in time.
        """
        deadline = time.monotonic() + timeout

        def check(found, what):
            if process is not None and process.returncode is not None:
                raise RuntimeError(f'{self.subject.node_name} exited with '
                                   f'{process.returncode}: {process.stderr().strip()}')
            if not found:
                details = f': {process.stderr().strip()}' if process is not None else ''
                raise RuntimeError(f'{self.subject.node_name} {what} within {timeout} s'
                                   f'{details}')

        def until(condition):
            return self.spin_until(
                lambda: condition() or (process is not None and process.returncode is not None),
                deadline - time.monotonic())

        services = (self._set_parameters, self._set_parameters_atomically,
                    self._get_parameters, self._describe_parameters)
        check(until(lambda: all(c.service_is_ready() for c in services)
                    and all(s.get_publisher_count() > 0 for s in self._subscriptions)),
              'not discovered')
        selected = self.get_parameters([name for name in ('steering_joint', 'input')
                                        if name in self.subject.table.specs])
        publisher = self.input_publisher(selected)
        check(until(lambda: publisher.get_subscription_count() > 0), 'not discovered')
        if not probe:
            return
        answered = False
        while not answered and time.monotonic() < deadline:
            self.publish_input(selected, 0.0)
            answered = self.spin_until(lambda: min(self.pending().values()) > 0,
                                       min(PROBE_INTERVAL_S, deadline - time.monotonic()))
        check(answered, 'did not answer')
        self.spin_for(PROBE_SETTLE_S)
        self.clear()

    def input_publisher(self, values):
        """Return our publisher of the input the node reads with parameter values."""
        if values['steering_joint']:
            return self.joint_state_publisher
        if values.get('input') == 'ackermann':
            return self.ackermann_publisher
        return self.angle_publishers[self.subject.angle_topic(values)]

    def publish_input(self, values, angle, stamp=None):
        """
        Publish angle (rad) on the input the node reads with parameter values.

        stamp: builtin_interfaces Time of a JointState or AckermannDriveStamped, None for zero.
        """
        if values['steering_joint']:
            self.publish_joint_state([values['steering_joint']], [angle], stamp)
        elif values.get('input') == 'ackermann':
            self.publish_ackermann(angle, stamp)
        else:
            self.publish_angle(angle, self.subject.angle_topic(values))

    def publish_ackermann(self, steering_angle, stamp=None):
        """Publish an AckermannDriveStamped of this drive.steering_angle (rad, a float32)."""
        message = AckermannDriveStamped()
        message.drive.steering_angle = float(steering_angle)
        if stamp is not None:
            message.header.stamp = stamp
        self.ackermann_publisher.publish(message)

    def publish_angle(self, delta, topic=None):
        """Publish a steering angle delta, rad, on steering_angle (or another angle topic)."""
        publisher = self.angle_publishers[topic] if topic else self.angle_publisher
        publisher.publish(Float64(data=float(delta)))

    def publish_wrench(self, force, torque=(0.0, 0.0, 0.0), frame_id='', topic=None):
        """Publish a tyre_wrench: force (N) and couple (N m) as 3-sequences, in frame_id."""
        message = WrenchStamped()
        message.header.frame_id = frame_id
        wrench = message.wrench
        wrench.force.x, wrench.force.y, wrench.force.z = map(float, force)
        wrench.torque.x, wrench.torque.y, wrench.torque.z = map(float, torque)
        (self.wrench_publishers[topic] if topic else self.wrench_publisher).publish(message)

    def publish_joint_state(self, names, positions, stamp=None):
        """Publish a JointState; stamp: builtin_interfaces Time, or None for a zero stamp."""
        message = JointState(name=list(names), position=[float(p) for p in positions])
        if stamp is not None:
            message.header.stamp = stamp
        self.joint_state_publisher.publish(message)

    def pending(self):
        """Return {output topic: number of messages received and not yet collected}."""
        return {topic: len(messages) for topic, messages in self._received.items()}

    def collect(self, count, timeout=REPLY_TIMEOUT_S):
        """
        Wait for, remove and return the next count WheelOutputs, oldest first.

        Of the axle node, each is a {topic: message} of the outputs subscribed.

        The node publishes each output topic once per valid input, reliably and in
        order, so the i-th message of every topic belongs to the i-th answered input.
        Raises TimeoutError saying how many messages each topic got.
        """
        if not self.spin_until(lambda: min(self.pending().values()) >= count, timeout):
            raise TimeoutError(f'expected {count} messages on each output within {timeout} s, '
                               f'got {self.pending()}')
        topics = [output.topic for output in self.outputs]
        groups = zip(*(self._received[topic][:count] for topic in topics))
        for messages in self._received.values():
            del messages[:count]
        if self.subject is WHEEL:
            return [WheelOutputs(*group) for group in groups]
        return [dict(zip(topics, group, strict=True)) for group in groups]

    def latest(self):
        """
        Return the newest message of every output, grouped as collect groups them; keep all.

        Reliable outputs arrive in order on each topic, so once every topic has its message of
        the last input published, the newest messages are that input's answer, whatever
        outputs of earlier inputs DDS resent late (after a flood) are queued before them.
        """
        topics = [output.topic for output in self.outputs]
        group = [self._received[topic][-1] for topic in topics]
        if self.subject is WHEEL:
            return WheelOutputs(*group)
        return dict(zip(topics, group, strict=True))

    def clear(self):
        """Drop every output received and not yet collected."""
        for messages in self._received.values():
            messages.clear()

    def _call(self, client, request, timeout):
        """
        Call a service; return the first response, resending the request every RESEND_S.

        A service that is ready on our side may not yet have matched our response reader (its
        reply is then lost), most often just after the node started; the parameter services
        answer a repeated request as the first, so resending is safe.
        """
        deadline = time.monotonic() + timeout
        futures = []
        while time.monotonic() < deadline:
            futures.append(client.call_async(request))
            if self.spin_until(lambda: any(future.done() for future in futures),
                               min(RESEND_S, deadline - time.monotonic())):
                return next(future for future in futures if future.done()).result()
        raise TimeoutError(f'{client.srv_name} did not answer within {timeout} s')

    def set_parameters(self, values, timeout=REPLY_TIMEOUT_S):
        """Call SetParameters with {name: value}; return the SetParametersResult list."""
        request = SetParameters.Request(parameters=[
            Parameter(name, value=value).to_parameter_msg() for name, value in values.items()])
        return self._call(self._set_parameters, request, timeout).results

    def set_parameters_atomically(self, values, timeout=REPLY_TIMEOUT_S):
        """Call SetParametersAtomically with {name: value}; return its SetParametersResult."""
        request = SetParametersAtomically.Request(parameters=[
            Parameter(name, value=value).to_parameter_msg() for name, value in values.items()])
        return self._call(self._set_parameters_atomically, request, timeout).result

    def get_parameters(self, names, timeout=REPLY_TIMEOUT_S):
        """Call GetParameters; return {name: Python value}."""
        response = self._call(self._get_parameters, GetParameters.Request(names=list(names)),
                              timeout)
        return {name: parameter_value_to_python(value)
                for name, value in zip(names, response.values)}

    def describe_parameters(self, names, timeout=REPLY_TIMEOUT_S):
        """Call DescribeParameters; return {name: ParameterDescriptor}."""
        response = self._call(self._describe_parameters,
                              DescribeParameters.Request(names=list(names)), timeout)
        return dict(zip(names, response.descriptors))
