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
The status of the steering input that the node reports on /diagnostics, as plain values.

The node counts its inputs (integer increments per message) and, every diagnostics_period s,
passes two Tally snapshots, the one now and the one of the report before, to input_status(),
which gives the level, the message and the key/values of diagnostic_updater's conventions. No
rclpy: levels are the ints of diagnostic_msgs/msg/DiagnosticStatus.
"""

from typing import NamedTuple

OK = 0
WARN = 1

# Why a steering input is ignored, in the order the node checks; the keys of its counters.
NON_FINITE_ANGLE = 'non-finite angle'
LENGTH_MISMATCH = 'name/position length mismatch'
JOINT_ABSENT = 'joint absent'
NON_FINITE_POSITION = 'non-finite position'
UNREACHABLE_ANGLE = 'road-wheel angle beyond reach'
# The axle node's (axle_node.py) inputs beyond the linkage's reach.
UNREACHABLE_STEERING_WHEEL_ANGLE = 'steering-wheel angle beyond reach'
UNREACHABLE_BICYCLE_ANGLE = 'bicycle angle beyond reach'
# A kingpin angle beyond the limits of the URDF's steering joint (geometry from a URDF).
BEYOND_JOINT_LIMITS = 'beyond the joint limits'
# Bytes on the input topic that do not decode as its message type (the node takes them raw).
MALFORMED = 'malformed message'
# An input before the node has a geometry: from the robot_description topic, none yet.
NO_GEOMETRY = 'no geometry yet'
IGNORE_CAUSES = (NON_FINITE_ANGLE, LENGTH_MISMATCH, JOINT_ABSENT, NON_FINITE_POSITION,
                 UNREACHABLE_ANGLE, BEYOND_JOINT_LIMITS, MALFORMED, NO_GEOMETRY)
# The axle's reach is narrowed to its URDF joints' limits: an input beyond them is unreachable.
AXLE_IGNORE_CAUSES = (NON_FINITE_ANGLE, LENGTH_MISMATCH, JOINT_ABSENT, NON_FINITE_POSITION,
                      UNREACHABLE_STEERING_WHEEL_ANGLE, UNREACHABLE_BICYCLE_ANGLE, MALFORMED,
                      NO_GEOMETRY)
# Why a tyre_wrench is ignored, in the order the node checks (MALFORMED: the node takes them raw
# too).
WRONG_FRAME = 'wrong frame'
NON_FINITE_COMPONENT = 'non-finite component'
WRENCH_IGNORE_CAUSES = (MALFORMED, WRONG_FRAME, NON_FINITE_COMPONENT)

NANOSECONDS = 1e9


class Tally(NamedTuple):
    """The node's input counters at one time; counts are totals since start-up."""

    time_ns: int
    """Node clock, ns (0 with use_sim_time before the first /clock)."""
    accepted: int
    """Valid steering inputs."""
    ignored: tuple
    """Ignored steering inputs, one count per cause (IGNORE_CAUSES, AXLE_IGNORE_CAUSES)."""
    wrenches_ignored: tuple
    """Ignored tyre wrenches, one count per WRENCH_IGNORE_CAUSES."""

    @property
    def received(self):
        """Return the steering inputs received, valid or not."""
        return self.accepted + sum(self.ignored)


def last_input_time(now_ns, before_ns, steady_ns, before_steady_ns, input_steady_ns,
                    jumped_to_ns):
    """
    Return the node clock, ns, at the last valid input, which came between two reports.

    now_ns, before_ns: the node clock at this report and at the one before (0: it stood);
    steady_ns, before_steady_ns, input_steady_ns: the steady clock at the two reports and at the
    input; jumped_to_ns: where the node clock last jumped back to (0: never). The input is
    placed between the two reports by its share of the steady time between them (exact for
    system time, and for sim time at a steady rate); if the clock started or jumped back since,
    its age is counted in steady time, from the jump at most.
    """
    if 0 < before_ns <= now_ns and steady_ns > before_steady_ns:
        share = (input_steady_ns - before_steady_ns) / (steady_ns - before_steady_ns)
        return before_ns + round(min(max(share, 0.0), 1.0) * (now_ns - before_ns))
    return max(now_ns - (steady_ns - input_steady_ns), jumped_to_ns)


def _ignored_since(now, before, causes, what):
    """Return 'n <what> ignored since the last report: k cause, ...', or '' when none were."""
    counts = [(cause, new - old) for cause, new, old in zip(causes, now, before, strict=True)
              if new != old]
    if not counts:
        return ''
    total = sum(count for _, count in counts)
    return (f'{total} {what} ignored since the last report: '
            + ', '.join(f'{count} {cause}' for cause, count in counts))


def input_status(now, before, last_input_ns, waiting_since_ns, input_timeout, clock_running,
                 clock_jump=None, causes=IGNORE_CAUSES):
    """
    Return (level, message, [(key, value)]) of the steering input for one report.

    now and before: Tally of this report and of the one before (or of start-up).
    last_input_ns: node clock at the last valid input, ns, or None before the first.
    waiting_since_ns: node clock at start-up (or when the clock first ran), ns.
    input_timeout: s without a valid input after which the level is WARN.
    clock_running: False when the node clock stands at 0 (use_sim_time, no /clock yet).
    clock_jump: None, or the node clock's last jump back since the report before, s (< 0).
    causes: those of the ignored counts (IGNORE_CAUSES, or the axle's AXLE_IGNORE_CAUSES).
    The level is WARN when no valid input came for input_timeout s, when inputs were ignored
    since the report before, when the clock does not run or jumped back; the message names
    each cause.
    """
    warnings = []
    if clock_jump is not None:
        warnings.append(f'the node clock jumped back {-clock_jump:.3f} s since the last report '
                        '(a replayed bag starting over?): input ages restart from the jump')
    if not clock_running:
        warnings.append('use_sim_time is set and no /clock has arrived: the node clock stands '
                        'at 0, ages and rates are unknown')
        age = None
    elif last_input_ns is None:
        waited = max(now.time_ns - waiting_since_ns, 0) / NANOSECONDS
        if waited > input_timeout:
            warnings.append(f'no valid steering input since start-up ({waited:.1f} s)')
        age = None
    else:
        age = max(now.time_ns - last_input_ns, 0) / NANOSECONDS
        if age > input_timeout:
            warnings.append(f'no valid steering input for {age:.1f} s '
                            f'(input_timeout {input_timeout!r} s)')
    for ignored in (_ignored_since(now.ignored, before.ignored, causes, 'steering inputs'),
                    _ignored_since(now.wrenches_ignored, before.wrenches_ignored,
                                   WRENCH_IGNORE_CAUSES, 'tyre wrenches')):
        if ignored:
            warnings.append(ignored)
    if warnings:
        level, message = WARN, '; '.join(warnings)
    elif last_input_ns is None:
        level, message = OK, 'no steering input yet'
    else:
        level, message = OK, 'valid steering inputs arriving'

    # Unknown while the clock stands, and over a period in which it started (from 0).
    elapsed = (now.time_ns - before.time_ns) / NANOSECONDS
    rate = (f'{(now.received - before.received) / elapsed:.1f}'
            if clock_running and before.time_ns > 0 and elapsed > 0.0 else 'unknown')
    values = [('input rate (Hz)', rate),
              ('inputs accepted', str(now.accepted))]
    values += [(f'inputs ignored: {cause}', str(count))
               for cause, count in zip(causes, now.ignored, strict=True)]
    values.append(('age of the last input (s)', 'no input yet' if last_input_ns is None
                   else 'unknown' if age is None else f'{age:.3f}'))
    values.append(('input_timeout (s)', repr(input_timeout)))
    values += [(f'tyre wrenches ignored: {cause}', str(count))
               for cause, count in zip(WRENCH_IGNORE_CAUSES, now.wrenches_ignored, strict=True)]
    return level, message, values
