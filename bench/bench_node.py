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
steer_tyre_node over DDS against its floor, a relay with the same interface, on each executor.

Every trial runs three processes besides this one: the subject (steer_tyre_node, or the relay
floor bench/relay_node.py) in a namespace of its own, a receiver (bench/output_receiver.py) and
a sender (bench/steering_sender.py). The sender publishes JointState inputs stamped with their
send time at a fixed rate for a fixed time, then waits until the subject has acknowledged them
all. Per input, latency is the arrival of the last of its stamped outputs (wheel_pose,
contact_point) minus its stamp; an input is lost unless every output arrives (the Float64 ones
are counted). The subject's CPU time is summed over its threads
(/proc/PID/task/*/schedstat) from the first send to CPU_DRAIN_S after the acknowledgement, and
so is the receiver's; the sender's is its own process time. Together they say how much of the
machine a trial used (/proc/stat's tick-sampled totals do not: here they gave a quarter of the
subject's own CPU time at 1 kHz).

For each executor, subject and rate the figures are the median over the repetitions (losses are
summed); node and relay trials alternate, and as the speed of the shared machine drifts from
minute to minute, the node-to-relay ratios are also given as the median of the ratios of each
repetition's adjacent node and relay trials ('paired'). The highest lossless rate is searched
upwards from the top rate in steps of SEARCH_FACTOR, once per executor and subject; it stops
where an input is lost or where the sender cannot keep the rate (then it is a lower bound). In
process, the time of one input callback without subscribers is measured for both subjects too,
and in fresh processes the import time of the kinematics and the node modules and the first
solve_float. measure_outputs() gives the cost per subscribed output at one rate: the node and
the relay with every output, only camber and none subscribed, against a subscription that does
nothing (bench/null_node.py), with the main (Python) thread's share of the CPU; the rest is
Fast DDS' threads. measure_axle() runs steer_axle_node (JointState input, rack linkage) beside
the wheel node at one rate: the wheel node and the axle node with every output subscribed and
the axle node with only steering_wheel_torque, interleaved, with the ratios of their CPU per
input in each repetition, each on Fast DDS' defaults and with the package's Fast DDS profile
(config/fastdds.xml). Its receiver is the native one (bench/native_receiver.c, C on rcl), which
leaves the node more of the 2 cores than the Python receiver, as a stack's C++ consumers would;
one more cell has the axle node's outputs all received by the Python receiver. measure_urdf()
runs the wheel node with its geometry from a URDF (robot_description) and with the same geometry
from its parameters, interleaved, with the ratio of their CPU per input in each repetition.

DDS stays on this machine (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST) on ROS_DOMAIN_ID 63 unless
the environment names another domain.
"""

import json
import os
from pathlib import Path
import selectors
import signal
import statistics
import subprocess
import sys
import tempfile
import time

os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.pop('ROS_LOCALHOST_ONLY', None)
os.environ.setdefault('ROS_DOMAIN_ID', '63')

import numpy as np  # noqa: E402
import rclpy  # noqa: E402
from rclpy.serialization import serialize_message  # noqa: E402
from relay_node import RelayNode  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Float64  # noqa: E402
from steer_tyre_kinematics.files import find_executable  # noqa: E402
from steer_tyre_kinematics.interface import JOINT_STATES_TOPIC  # noqa: E402
from steer_tyre_kinematics.interface import STEERING_ANGLE_TOPIC  # noqa: E402
from steer_tyre_kinematics.node import SteerTyreNode  # noqa: E402
from steer_tyre_kinematics.parameters import EXECUTOR_CHOICES  # noqa: E402
from steer_tyre_kinematics.urdf import wheel_from_urdf  # noqa: E402
import yaml  # noqa: E402

BENCH = Path(__file__).resolve().parent
# The package's Fast DDS profile, and the variable that makes a process load it (Fast DDS 2.14).
FASTDDS_PROFILE = BENCH.parent / 'config' / 'fastdds.xml'
PROFILES_FILE_VARIABLE = 'FASTRTPS_DEFAULT_PROFILES_FILE'
SUBJECTS = ('node', 'relay')
JOINT = 'steer'
# After the last send: the subject's CPU time is read after CPU_DRAIN_S, the receiver is
# stopped after DRAIN_S.
CPU_DRAIN_S = 0.3
DRAIN_S = 1.0
START_TIMEOUT_S = 30.0
SEARCH_FACTOR = 1.25
SEARCH_LIMIT_HZ = 20000.0
# The sender keeps a rate if it sends at least this share of it.
SENDER_KEPT_RATE = 0.97
CALLBACK_INPUTS = 20000
# The wheel node's inputs: the position of joint JOINT on joint_states (steering_joint JOINT,
# every cell but measure_joints' second) or steering_angle (Float64, steering_joint empty).
STEERING_INPUTS = (JOINT_STATES_TOPIC, STEERING_ANGLE_TOPIC)
# The sender's wait for the acknowledgement of its last inputs, s (steering_sender.py).
SENDER_ACK_TIMEOUT_S = 10.0
# measure_outputs(): the subscribed sets of outputs, and the subjects that publish nothing.
OUTPUT_SETS = ('all', 'camber', 'none')
NULL_SUBJECTS = ('null', 'null_raw')


def read_line(process, timeout):
    """Return the next stdout line of process, or raise RuntimeError after timeout s."""
    with selectors.DefaultSelector() as selector:
        selector.register(process.stdout, selectors.EVENT_READ)
        if not selector.select(timeout):
            raise RuntimeError(f'{process.args[1]} said nothing in {timeout} s')
    line = process.stdout.readline()
    if not line:
        raise RuntimeError(f'{process.args[1]} ended: exit code {process.wait()}')
    return line.strip()


def start_python(script, *arguments):
    """Start a script of bench/ with this Python, stdout piped."""
    return subprocess.Popen([sys.executable, str(BENCH / script), *map(str, arguments)],
                            stdout=subprocess.PIPE, text=True)


def steering_joint_arguments(steering_input):
    """Return the ROS arguments that put the wheel node's input on steering_input, a topic."""
    return ('-p', f'steering_joint:={JOINT}') if steering_input == JOINT_STATES_TOPIC else ()


def thread_cpu_ns(pid):
    """Return the CPU time, ns, of each thread of process pid so far: {tid: ns}."""
    times = {}
    for task in Path(f'/proc/{pid}/task').iterdir():
        try:
            times[int(task.name)] = int((task / 'schedstat').read_text().split()[0])
        except (FileNotFoundError, ProcessLookupError):
            pass  # a thread that ended while being read
    return times


def middleware_environment(middleware):
    """
    Return the environment of a subject on Fast DDS' defaults ('default') or the profile.

    'profile': FASTRTPS_DEFAULT_PROFILES_FILE names config/fastdds.xml, as its comment says to
    start a node with it; 'default': that variable is unset, whatever this process has.
    """
    environment = dict(os.environ)
    environment.pop(PROFILES_FILE_VARIABLE, None)
    if middleware == 'profile':
        environment[PROFILES_FILE_VARIABLE] = str(FASTDDS_PROFILE)
    return environment


class SubjectProcess:
    """
    A subject in its own process and namespace, on one executor.

    'node', the relay floor 'relay', the subscription that does nothing, 'null' (deserialised)
    and 'null_raw' (raw bytes) of bench/null_node.py, or steer_axle_node, 'axle'; in namespace
    /bench_<subject> (/bench_<subject>_profile with the profile) unless told another, its stderr
    where told (a file), else this process's; on Fast DDS' defaults, or with the package's
    profile, config/fastdds.xml, for middleware 'profile' (middleware_environment); ros_args:
    more ROS arguments (a params file); steering_input: the wheel node's input topic, of
    STEERING_INPUTS (the axle node's is joint_states).
    """

    def __init__(self, subject, executor, namespace=None, stderr=None, middleware='default',
                 ros_args=(), steering_input=JOINT_STATES_TOPIC):
        self.namespace = namespace or f'/bench_{subject}' + (
            '' if middleware == 'default' else f'_{middleware}')
        ros_args = ['--ros-args', '-r', f'__ns:={self.namespace}', '-p', f'executor:={executor}',
                    *ros_args]
        if subject in ('node', 'axle'):
            program = 'steer_tyre_node' if subject == 'node' else 'steer_axle_node'
            command = [find_executable(program), *ros_args,
                       *steering_joint_arguments(steering_input)]
        elif subject == 'relay':
            command = [sys.executable, str(BENCH / 'relay_node.py'), *ros_args]
        else:
            command = [sys.executable, str(BENCH / 'null_node.py'), *ros_args,
                       '-p', f"raw:={'true' if subject == 'null_raw' else 'false'}"]
        self.process = subprocess.Popen(command, stderr=stderr,
                                        env=middleware_environment(middleware))

    def thread_cpu_ns(self):
        """Return the CPU time, ns, of each thread of the process so far: {tid: ns}."""
        return thread_cpu_ns(self.process.pid)

    def cpu_ns(self):
        """Return the CPU time, ns, of all the threads of the process so far."""
        return sum(self.thread_cpu_ns().values())

    def main_thread_cpu_ns(self):
        """Return the CPU time, ns, of the main thread (Python's; the others are Fast DDS')."""
        return self.thread_cpu_ns().get(self.process.pid, 0)

    def stop(self):
        """End the process with SIGINT."""
        self.process.send_signal(signal.SIGINT)
        self.process.wait(timeout=20)


def run_trial(subject, rate, duration, subscribed='all', table='wheel',
              ack_timeout=SENDER_ACK_TIMEOUT_S, receiver='python',
              steering_input=JOINT_STATES_TOPIC):
    """
    Return the figures of one trial of subject (a running SubjectProcess) at rate, Hz.

    subscribed: the outputs the receiver subscribes to, as output_receiver.py takes them ('all',
    'none', 'camber,...'), of its table ('wheel', 'axle'). Outputs without a header (Float64)
    are timed by their order, as reliable outputs arrive in the order of the inputs, when every
    input got one. With none subscribed there is no latency, and lost is None: sender_acked and
    the CPU remain. ack_timeout: s, how long the sender waits for the acknowledgement of its
    last inputs before it exits. receiver: 'python' (rclpy) or 'native' (C on rcl), as
    output_receiver.py takes it. steering_input: the topic the sender sends on, of
    STEERING_INPUTS; on steering_angle (Float64, no stamp) the node stamps its outputs by its
    clock, so that all of them are timed by their order.
    """
    with tempfile.TemporaryDirectory(prefix='bench_node_') as directory:
        record_path = Path(directory) / 'record.json'
        stamps_path = Path(directory) / 'stamps.json'
        receiver = start_python('output_receiver.py', subject.namespace, record_path, subscribed,
                                table, receiver)
        try:
            if read_line(receiver, START_TIMEOUT_S) != 'ready':
                raise RuntimeError('output_receiver did not get ready')
            sender = start_python('steering_sender.py', subject.namespace, rate, duration,
                                  stamps_path, ack_timeout, steering_input)
            if read_line(sender, START_TIMEOUT_S) != 'sending':
                raise RuntimeError('steering_sender did not start sending')
            cpu_start, main_start = subject.cpu_ns(), subject.main_thread_cpu_ns()
            receiver_start = sum(thread_cpu_ns(receiver.pid).values())
            sent = json.loads(read_line(sender, duration * 3 + START_TIMEOUT_S))
            sender.wait()
            time.sleep(CPU_DRAIN_S)
            main_ns = subject.main_thread_cpu_ns() - main_start
            cpu_ns = subject.cpu_ns() - cpu_start
            receiver_ns = sum(thread_cpu_ns(receiver.pid).values()) - receiver_start
            time.sleep(DRAIN_S - CPU_DRAIN_S)
        finally:
            receiver.send_signal(signal.SIGINT)
            receiver.wait(timeout=20)
        record = json.loads(record_path.read_text())
        send_stamps = json.loads(stamps_path.read_text())
    stamped, ordered = record['arrivals'], record.get('ordered_arrivals', {})
    counts = record['counts']
    if steering_input != JOINT_STATES_TOPIC:
        # The node's stamps are its own, in the order of the inputs.
        ordered = {**ordered, **{topic: [arrival for _, arrival in sorted(pairs)]
                                 for topic, pairs in stamped.items()}}
        counts = {**counts, **{topic: len(pairs) for topic, pairs in stamped.items()}}
        stamped = {}
    # Latency: the last of the outputs of an input to arrive, minus its send stamp.
    arrivals = [dict(pairs) for pairs in stamped.values()]
    arrivals += [dict(zip(send_stamps, times)) for times in ordered.values()
                 if len(times) == len(send_stamps)]
    subscribed_count = len(record['arrivals']) + len(record['counts'])
    stamps = set.intersection(*(set(by_stamp) for by_stamp in arrivals)) if arrivals else set()
    latencies_us = np.array([max(by_stamp[stamp] for by_stamp in arrivals) - stamp
                             for stamp in stamps]) / 1e3
    # Lost inputs in one run leave one long gap between the send stamps of delivered ones; a
    # sender that paused sends the inputs it missed back to back when it resumes.
    gaps_ms = np.diff(np.sort(np.fromiter(stamps, dtype=np.int64, count=len(stamps)))) / 1e6
    send_gaps_ms = np.diff(np.array(send_stamps, dtype=np.int64)) / 1e6
    delivered = min([*([len(stamps)] if stamped else []), *counts.values()], default=None)
    return {
        'rate_hz': rate,
        'subscribed': subscribed_count,
        'sent': sent['sent'],
        'sent_hz': sent['sent'] / sent['seconds'],
        'lost': sent['sent'] - delivered if delivered is not None else None,
        'p50_us': float(np.percentile(latencies_us, 50)) if stamps else None,
        'p99_us': float(np.percentile(latencies_us, 99)) if stamps else None,
        'cpu_us_per_input': cpu_ns / 1e3 / sent['sent'],
        'cpu_main_thread_us_per_input': main_ns / 1e3 / sent['sent'],
        'receiver_cpu_us_per_input': receiver_ns / 1e3 / sent['sent'],
        'sender_cpu_us_per_input': sent['cpu_s'] * 1e6 / sent['sent'],
        'longest_gap_ms': float(gaps_ms.max()) if gaps_ms.size else None,
        'longest_send_gap_ms': float(send_gaps_ms.max()) if send_gaps_ms.size else None,
        'sender_acked': sent['acked'],
    }


def summarise(trials):
    """Return the medians of a list of trials at one rate; losses and inputs are summed."""
    def median(key):
        values = [trial[key] for trial in trials if trial.get(key) is not None]
        return statistics.median(values) if values else None
    losses = [trial['lost'] for trial in trials if trial['lost'] is not None]
    return {'rate_hz': trials[0]['rate_hz'], 'repetitions': len(trials),
            'sent': sum(trial['sent'] for trial in trials),
            'lost': sum(losses) if losses else None,
            'sender_acked': all(trial['sender_acked'] for trial in trials),
            **{key: max((trial[key] for trial in trials if trial.get(key) is not None),
                        default=None) for key in ('longest_gap_ms', 'longest_send_gap_ms')},
            **{key: median(key) for key in ('sent_hz', 'p50_us', 'p99_us', 'cpu_us_per_input',
                                            'cpu_main_thread_us_per_input',
                                            'receiver_cpu_us_per_input',
                                            'sender_cpu_us_per_input')}}


def paired_ratios(node_trials, relay_trials):
    """Return the medians over repetitions of node / relay latency p50 and CPU per input."""
    def median_ratio(key):
        ratios = [node[key] / relay[key] for node, relay in zip(node_trials, relay_trials)
                  if node[key] is not None and relay[key]]
        return statistics.median(ratios) if ratios else None
    return {'p50': median_ratio('p50_us'), 'cpu': median_ratio('cpu_us_per_input')}


def highest_lossless_rate(subject, start_rate, duration):
    """Return (rate, Hz, the highest lossless one tried; whether the sender limited it)."""
    best, rate = None, start_rate
    while rate <= SEARCH_LIMIT_HZ:
        trial = run_trial(subject, rate, duration)
        if trial['sent_hz'] < SENDER_KEPT_RATE * rate:
            return best, True
        if trial['lost']:
            return best, False
        best, rate = rate, round(rate * SEARCH_FACTOR)
    return best, False


def callback_us(node_class, inputs=CALLBACK_INPUTS, ros_args=(),
                steering_input=JOINT_STATES_TOPIC):
    """
    Return the in-process time of one input callback, us, without subscribers.

    ros_args: more ROS arguments of the node (a params file); steering_input: the input topic,
    of STEERING_INPUTS (steering_angle: the wheel node only).
    """
    rclpy.init(args=['--ros-args', *steering_joint_arguments(steering_input), *ros_args])
    try:
        node = node_class()
        angles = [-0.7 + 1.4 * i / inputs for i in range(inputs)]
        if steering_input == JOINT_STATES_TOPIC:
            messages = [JointState(name=[JOINT], position=[angle]) for angle in angles]
            for message in messages:
                message.header.stamp.sec = 1
            callback = node._on_joint_state
        else:
            messages = [Float64(data=angle) for angle in angles]
            callback = node._on_steering_angle
        if node_class is SteerTyreNode:  # it takes its input raw
            messages = [serialize_message(message) for message in messages]
        start = time.perf_counter()
        for message in messages:
            callback(message)
        seconds = time.perf_counter() - start
        node.destroy_node()
    finally:
        rclpy.try_shutdown()
    return seconds / inputs * 1e6


STARTUP_PROBE = """
import sys, time
start = time.perf_counter()
from steer_tyre_kinematics.kinematics import KingpinGeometry, solve_float
imported_kinematics = time.perf_counter()
import steer_tyre_kinematics.node
imported_node = time.perf_counter()
geometry = KingpinGeometry(-0.087, 0.227, 0.03, -0.02, 0.3)
first = time.perf_counter()
solve_float(geometry, 0.1)
print(imported_kinematics - start, imported_node - imported_kinematics,
      time.perf_counter() - first)
"""


def startup(repeats):
    """Return the medians, over fresh processes, of import times, ms, and the first solve, us."""
    samples = [[float(value) for value in subprocess.run(
        [sys.executable, '-c', STARTUP_PROBE], capture_output=True, text=True,
        check=True).stdout.split()] for _ in range(repeats)]
    kinematics_s, node_s, first_s = (statistics.median(column) for column in zip(*samples))
    return {'import_kinematics_ms': kinematics_s * 1e3, 'import_node_more_ms': node_s * 1e3,
            'first_solve_float_us': first_s * 1e6}


def measure(executors=EXECUTOR_CHOICES, rates=(100, 500, 1000), duration=10.0, repeats=5,
            search_duration=5.0, ack_timeout=SENDER_ACK_TIMEOUT_S):
    """Return the node's and the relay's figures per executor; see the module docstring."""
    report = {'startup': startup(max(repeats, 3)),
              'callback_us': {'node': callback_us(SteerTyreNode), 'relay': callback_us(RelayNode)},
              'executors': {}}
    for executor in executors:
        trials = {subject: {rate: [] for rate in rates} for subject in SUBJECTS}
        for repetition in range(repeats):
            subjects = {subject: SubjectProcess(subject, executor) for subject in SUBJECTS}
            try:
                for rate in rates:
                    order = SUBJECTS if (repetition + rates.index(rate)) % 2 == 0 \
                        else SUBJECTS[::-1]
                    for subject in order:
                        trial = run_trial(subjects[subject], rate, duration,
                                          ack_timeout=ack_timeout)
                        trials[subject][rate].append(trial)
                        print(f'  {executor:15s} {subject:5s} {rate:6.0f} Hz: lost '
                              f'{trial["lost"]}, p50 {trial["p50_us"]:.0f} us, '
                              f'cpu {trial["cpu_us_per_input"]:.0f} us/input, longest gap '
                              f'{trial["longest_gap_ms"]:.1f} ms', file=sys.stderr)
                if repetition == repeats - 1 and search_duration:
                    searched = {subject: highest_lossless_rate(
                        subjects[subject], max(rates), search_duration) for subject in SUBJECTS}
            finally:
                for process in subjects.values():
                    process.stop()
        report['executors'][executor] = {
            subject: {
                'rates': [summarise(trials[subject][rate]) for rate in rates],
                **({'highest_lossless_hz': searched[subject][0],
                    'highest_lossless_limited_by_sender': searched[subject][1]}
                   if search_duration else {}),
            } for subject in SUBJECTS}
        report['executors'][executor]['paired_ratios'] = [
            {'rate_hz': rate, **paired_ratios(trials['node'][rate], trials['relay'][rate])}
            for rate in rates]
    return report


def measure_outputs(subscribed_sets=OUTPUT_SETS, rate=1000, duration=5.0, repeats=3,
                    executor='events', ack_timeout=SENDER_ACK_TIMEOUT_S):
    """
    Return the figures per subject and subscribed set at rate, Hz, on one executor.

    The node and the relay are measured with each subscribed set (output_receiver.py's
    argument: 'all', 'camber', 'none'); the subscriptions that do nothing ('null', 'null_raw')
    have no outputs and are measured with 'none' only. In each repetition the trials of every
    subject alternate, in an order that turns from one set to the next; paired ratios are those
    of node to relay in the same repetition and set.
    """
    cells = [(subject, subscribed) for subscribed in subscribed_sets for subject in SUBJECTS]
    if 'none' in subscribed_sets:
        cells += [(subject, 'none') for subject in NULL_SUBJECTS]
    trials = {cell: [] for cell in cells}
    for repetition in range(repeats):
        processes = {subject: SubjectProcess(subject, executor)
                     for subject in {subject for subject, _ in cells}}
        try:
            for subscribed in subscribed_sets:
                order = [cell for cell in cells if cell[1] == subscribed]
                shift = (repetition + subscribed_sets.index(subscribed)) % len(order)
                for cell in order[shift:] + order[:shift]:
                    trial = run_trial(processes[cell[0]], rate, duration, subscribed,
                                      ack_timeout=ack_timeout)
                    trials[cell].append(trial)
                    print(f'  outputs {executor} {cell[0]:8s} {subscribed:6s} {rate:.0f} Hz: '
                          f"lost {trial['lost']}, p50 {trial['p50_us']}, cpu "
                          f"{trial['cpu_us_per_input']:.0f} us/input (main thread "
                          f"{trial['cpu_main_thread_us_per_input']:.0f})", file=sys.stderr)
        finally:
            for process in processes.values():
                process.stop()
    return {'executor': executor, 'rate_hz': rate, 'duration_s': duration,
            'subscribed_sets': list(subscribed_sets),
            'cells': [{'subject': subject, 'subscribed': subscribed,
                       'outputs_subscribed': trials[subject, subscribed][0]['subscribed'],
                       **summarise(trials[subject, subscribed])}
                      for subject, subscribed in cells],
            'paired_ratios': [{'subscribed': subscribed,
                               **paired_ratios(trials['node', subscribed],
                                               trials['relay', subscribed])}
                              for subscribed in subscribed_sets]}


# measure_axle(): (name, subject, subscribed outputs, receiver table, receiver, middleware) of
# each cell, in the order of a repetition; middleware as SubjectProcess takes it.
AXLE_CELLS = (('wheel_all', 'node', 'all', 'wheel', 'native', 'default'),
              ('wheel_all_profile', 'node', 'all', 'wheel', 'native', 'profile'),
              ('axle_all', 'axle', 'all', 'axle', 'native', 'default'),
              ('axle_all_profile', 'axle', 'all', 'axle', 'native', 'profile'),
              ('axle_torque', 'axle', 'steering_wheel_torque', 'axle', 'native', 'default'),
              ('axle_torque_profile', 'axle', 'steering_wheel_torque', 'axle', 'native',
               'profile'),
              ('axle_all_python', 'axle', 'all', 'axle', 'python', 'default'))
# measure_axle()'s ratios: name -> (the axle cell, the wheel cell of its denominator).
AXLE_RATIOS = {'all': ('axle_all', 'wheel_all'),
               'torque': ('axle_torque', 'wheel_all'),
               'all_profile': ('axle_all_profile', 'wheel_all_profile'),
               'torque_profile': ('axle_torque_profile', 'wheel_all_profile')}


def measure_axle(rate=1000, duration=60.0, repeats=1, executor='events',
                 ack_timeout=SENDER_ACK_TIMEOUT_S):
    """
    Return the axle node's figures beside the wheel node's at rate, Hz, on one executor.

    Per repetition, the cells of AXLE_CELLS in an order that turns from one repetition to the
    next: with the native receiver, the wheel node with all its outputs subscribed, the axle
    node with all of its and with only steering_wheel_torque, each on Fast DDS' defaults and
    with config/fastdds.xml; and the axle node with all subscribed by the Python receiver, as
    the rest of the benchmark receives. Ratios (AXLE_RATIOS): the axle's CPU per input over the
    wheel's with all subscribed (native receivers) on the same middleware settings, the median
    over repetitions of the two in the same repetition (cpu_ratios_per_repetition: each).
    """
    trials = {name: [] for name, *_ in AXLE_CELLS}
    ratios = {name: [] for name in AXLE_RATIOS}
    for repetition in range(repeats):
        processes = {}
        for _, subject, *_, middleware in AXLE_CELLS:
            if (subject, middleware) not in processes:
                processes[subject, middleware] = SubjectProcess(subject, executor,
                                                                middleware=middleware)
        try:
            shift = repetition % len(AXLE_CELLS)
            for name, subject, subscribed, table, receiver, middleware in (
                    AXLE_CELLS[shift:] + AXLE_CELLS[:shift]):
                trial = run_trial(processes[subject, middleware], rate, duration, subscribed,
                                  table, ack_timeout, receiver)
                trials[name].append(trial)
                print(f'  axle {executor} {name:19s} {rate:.0f} Hz: lost {trial["lost"]}, p99 '
                      f'{trial["p99_us"]} us, cpu {trial["cpu_us_per_input"]:.0f} us/input',
                      file=sys.stderr)
        finally:
            for process in processes.values():
                process.stop()
        for name, (axle, wheel) in AXLE_RATIOS.items():
            ratios[name].append(trials[axle][-1]['cpu_us_per_input']
                                / trials[wheel][-1]['cpu_us_per_input'])
    return {'executor': executor, 'rate_hz': rate, 'duration_s': duration,
            'cells': {name: {'subject': subject, 'subscribed': subscribed, 'receiver': receiver,
                             'middleware': middleware,
                             'outputs_subscribed': trials[name][0]['subscribed'],
                             **summarise(trials[name])}
                      for name, subject, subscribed, _, receiver, middleware in AXLE_CELLS},
            'cpu_ratio_to_wheel_all': {name: statistics.median(values)
                                       for name, values in ratios.items()},
            'cpu_ratios_per_repetition': ratios}


# measure_urdf(): the wheel node's steering joint 'steer' (JOINT) in a URDF, a tilted kingpin
# above a wheel cylinder off the hinge's origin, its limits beyond the sender's +-0.6 rad.
BENCH_URDF = f"""<?xml version="1.0"?>
<robot name="bench_car">
  <link name="base_link"/>
  <link name="{JOINT}_hinge"/>
  <joint name="{JOINT}" type="revolute">
    <parent link="base_link"/><child link="{JOINT}_hinge"/>
    <origin xyz="1.23 0.7 0.75" rpy="0 0 0"/><axis xyz="-0.087 -0.2245 0.97"/>
    <limit lower="-0.7" upper="0.7" effort="10" velocity="1"/>
  </joint>
  <link name="{JOINT}_wheel">
    <collision><origin xyz="0 0.01 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.3" length="0.2"/></geometry></collision>
  </link>
  <joint name="{JOINT}_wheel_joint" type="continuous">
    <parent link="{JOINT}_hinge"/><child link="{JOINT}_wheel"/>
    <origin xyz="-0.03 0.08 -0.45" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
</robot>
"""
# Its cells: the geometry from the parameters that urdf.py derives from BENCH_URDF, and from
# BENCH_URDF itself as robot_description.
URDF_CELLS = ('parameters', 'urdf')


def urdf_cell_parameters():
    """Return {cell: the wheel node's parameters} of URDF_CELLS: the same geometry in both."""
    wheel = wheel_from_urdf(BENCH_URDF, JOINT)
    return {'parameters': dict(wheel.parameters, frame_id=wheel.base_frame),
            'urdf': {'robot_description': BENCH_URDF, 'urdf_steering_joint': JOINT}}


def measure_pair(cell_parameters, label, rate, duration, repeats, executor, ack_timeout,
                 steering_input=JOINT_STATES_TOPIC):
    """
    Return (trials, ratios, callbacks) of the wheel node in two cells of parameters, interleaved.

    cell_parameters: {cell: the node's parameters}, two cells, the second measured against the
    first; both at rate, Hz, every output subscribed, one node process per cell (namespace
    /bench_<label>_<cell>), the two trials of a repetition in an order that turns from one
    repetition to the next. ratios: per repetition, the second cell's CPU per input over the
    first's; callbacks: per cell, each repetition's in-process time of the input callback,
    without DDS (callback_us). steering_input: the node's input topic, of STEERING_INPUTS.
    """
    cells = tuple(cell_parameters)
    trials = {cell: [] for cell in cells}
    ratios = []
    callbacks = {cell: [] for cell in cells}
    with tempfile.TemporaryDirectory(prefix=f'bench_{label}_') as directory:
        arguments = {}
        for cell, values in cell_parameters.items():
            path = Path(directory) / f'{cell}.yaml'
            path.write_text(yaml.safe_dump({'/**': {'ros__parameters': values}}),
                            encoding='utf-8')
            arguments[cell] = ('--params-file', str(path))
        for repetition in range(repeats):
            processes = {cell: SubjectProcess('node', executor, f'/bench_{label}_{cell}',
                                              ros_args=arguments[cell],
                                              steering_input=steering_input)
                         for cell in cells}
            try:
                order = cells if repetition % 2 == 0 else cells[::-1]
                for cell in order:
                    trial = run_trial(processes[cell], rate, duration, ack_timeout=ack_timeout,
                                      steering_input=steering_input)
                    trials[cell].append(trial)
                    print(f'  {label} {executor} {cell:10s} {rate:.0f} Hz: lost {trial["lost"]}, '
                          f'cpu {trial["cpu_us_per_input"]:.1f} us/input (main thread '
                          f'{trial["cpu_main_thread_us_per_input"]:.1f})', file=sys.stderr)
            finally:
                for process in processes.values():
                    process.stop()
            ratios.append(trials[cells[1]][-1]['cpu_us_per_input']
                          / trials[cells[0]][-1]['cpu_us_per_input'])
            for cell in order:
                callbacks[cell].append(callback_us(SteerTyreNode, ros_args=arguments[cell],
                                                   steering_input=steering_input))
    return trials, ratios, callbacks


def measure_urdf(rate=1000, duration=30.0, repeats=2, executor='events',
                 ack_timeout=SENDER_ACK_TIMEOUT_S):
    """
    Return the wheel node's CPU per input with its geometry from a URDF and from parameters.

    measure_pair of URDF_CELLS: the ratio of the URDF cell's CPU per input to the parameters' is
    the median over repetitions of the two in the same repetition. The URDF is parsed at
    start-up only: the per-input path is the same code, placed in B. In process
    (callback_us), each repetition also times both cells' input callbacks without DDS: the
    median of each and of their ratios.
    """
    trials, ratios, callbacks = measure_pair(urdf_cell_parameters(), 'urdf', rate, duration,
                                             repeats, executor, ack_timeout)
    callback_ratios = [urdf / parameters for urdf, parameters
                       in zip(callbacks['urdf'], callbacks['parameters'])]
    return {'executor': executor, 'rate_hz': rate, 'duration_s': duration,
            'cells': {cell: summarise(trials[cell]) for cell in URDF_CELLS},
            'callback_us': {cell: statistics.median(callbacks[cell]) for cell in URDF_CELLS},
            'callback_ratio_urdf_to_parameters': statistics.median(callback_ratios),
            'cpu_ratio_urdf_to_parameters': statistics.median(ratios),
            'cpu_ratios_per_repetition': ratios}


# measure_joints(): BENCH_URDF with its steering joint renamed, so that the input joint JOINT
# (the sender's, on joint_states) is not the joint the node publishes there; the cells without
# and with publish_joint_states, for each of STEERING_INPUTS (on joint_states the node's own
# message comes back on its input topic; on steering_angle it does not).
JOINTS_URDF_JOINT = f'{JOINT}_knuckle'
JOINTS_URDF = BENCH_URDF.replace(f'<joint name="{JOINT}" ', f'<joint name="{JOINTS_URDF_JOINT}" ')
JOINTS_CELLS = ('without', 'with')


def joints_cell_parameters():
    """Return {cell: the wheel node's parameters} of JOINTS_CELLS: the URDF geometry in both."""
    urdf = {'robot_description': JOINTS_URDF, 'urdf_steering_joint': JOINTS_URDF_JOINT}
    return {'without': urdf, 'with': dict(urdf, publish_joint_states=True)}


def measure_joints(rate=1000, duration=30.0, repeats=2, executor='events',
                   ack_timeout=SENDER_ACK_TIMEOUT_S):
    """
    Return the wheel node's CPU per input without and with publish_joint_states, per input.

    'inputs': {input topic: its figures} of STEERING_INPUTS, each a measure_pair of
    JOINTS_CELLS. With publish_joint_states the node also encodes and publishes one JointState
    per input; with its input on joint_states (as in every other node cell) it also takes that
    message back on its input subscription, where its bytes tell it apart (skipped), which on
    steering_angle (Float64) it does not. The ratio is with over without, the median over
    repetitions of the two in one repetition; the callbacks in process (callback_us, without
    DDS) as measure_urdf's.
    """
    inputs = {}
    for steering_input in STEERING_INPUTS:
        trials, ratios, callbacks = measure_pair(
            joints_cell_parameters(), f'joints_{steering_input}', rate, duration, repeats,
            executor, ack_timeout, steering_input)
        inputs[steering_input] = {
            'cells': {cell: summarise(trials[cell]) for cell in JOINTS_CELLS},
            'callback_us': {cell: statistics.median(callbacks[cell]) for cell in JOINTS_CELLS},
            'cpu_ratio_with_to_without': statistics.median(ratios),
            'cpu_ratios_per_repetition': ratios}
    return {'executor': executor, 'rate_hz': rate, 'duration_s': duration, 'inputs': inputs}


def main():
    """Print the report as JSON."""
    print(json.dumps(measure(), indent=2))


if __name__ == '__main__':
    main()
