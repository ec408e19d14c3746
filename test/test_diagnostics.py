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

"""diagnostics.input_status: levels, messages and key/values from the node's counters."""

from diagnostic_msgs.msg import DiagnosticStatus
import pytest
from steer_tyre_kinematics import diagnostics
from steer_tyre_kinematics.diagnostics import input_status
from steer_tyre_kinematics.diagnostics import Tally

S = 10**9
NONE_IGNORED = (0,) * len(diagnostics.IGNORE_CAUSES)
NO_WRENCH_IGNORED = (0,) * len(diagnostics.WRENCH_IGNORE_CAUSES)


def ignored(*counts):
    """Return the ignored counts by cause: counts for the first causes, 0 for the others."""
    return counts + NONE_IGNORED[len(counts):]


START = 1000 * S


def non_finite_wrenches(count):
    """Return the ignored tyre wrench counts by cause: count with a non-finite component."""
    return tuple(count if cause == diagnostics.NON_FINITE_COMPONENT else 0
                 for cause in diagnostics.WRENCH_IGNORE_CAUSES)


def tally(seconds, accepted=0, ignored=NONE_IGNORED, wrenches=NO_WRENCH_IGNORED):
    return Tally(START + int(seconds * S), accepted, ignored, wrenches)


def status(now, before, last_input_s=None, timeout=1.0, clock_running=True):
    last_input = None if last_input_s is None else START + int(last_input_s * S)
    level, message, values = input_status(now, before, last_input, START, timeout,
                                          clock_running)
    return level, message, dict(values)


def test_levels_are_diagnostic_msgs_levels():
    assert bytes([diagnostics.OK]) == DiagnosticStatus.OK
    assert bytes([diagnostics.WARN]) == DiagnosticStatus.WARN


def test_ok_while_valid_inputs_arrive():
    level, message, values = status(tally(2.0, 150), tally(1.0, 50), last_input_s=1.99)
    assert (level, message) == (diagnostics.OK, 'valid steering inputs arriving')
    assert values['input rate (Hz)'] == '100.0'
    assert values['inputs accepted'] == '150'
    assert values['age of the last input (s)'] == '0.010'
    assert values['input_timeout (s)'] == '1.0'


def test_waiting_for_the_first_input_then_warn_after_the_timeout():
    assert status(tally(0.5), tally(0.0))[:2] == (diagnostics.OK, 'no steering input yet')
    level, message, values = status(tally(1.5), tally(0.5))
    assert (level, message) == (diagnostics.WARN,
                                'no valid steering input since start-up (1.5 s)')
    assert values['age of the last input (s)'] == 'no input yet'


def test_warn_when_the_last_input_is_older_than_the_timeout():
    assert status(tally(3.0, 5), tally(2.0, 5), last_input_s=2.0)[0] == diagnostics.OK
    level, message, values = status(tally(3.0, 5), tally(2.0, 5), last_input_s=1.75)
    assert (level, message) == (diagnostics.WARN,
                                'no valid steering input for 1.2 s (input_timeout 1.0 s)')
    assert values['input rate (Hz)'] == '0.0'
    assert values['age of the last input (s)'] == '1.250'


def test_ignored_inputs_warn_with_their_causes_and_count_in_the_rate():
    level, message, values = status(
        tally(2.0, 10, ignored(3, 0, 1), non_finite_wrenches(2)),
        tally(1.0, 5, ignored(1, 0, 1)),
        last_input_s=1.9)
    assert level == diagnostics.WARN
    assert message == ('2 steering inputs ignored since the last report: 2 non-finite angle; '
                       '2 tyre wrenches ignored since the last report: 2 non-finite component')
    assert values['input rate (Hz)'] == '7.0'
    assert values['inputs ignored: non-finite angle'] == '3'
    assert values['inputs ignored: joint absent'] == '1'
    assert values['tyre wrenches ignored: non-finite component'] == '2'
    # The next report, with nothing new ignored, is OK again.
    level, message, _ = status(tally(3.0, 20, ignored(3, 0, 1), non_finite_wrenches(2)),
                               tally(2.0, 10, ignored(3, 0, 1), non_finite_wrenches(2)),
                               last_input_s=2.9)
    assert (level, message) == (diagnostics.OK, 'valid steering inputs arriving')


def test_several_causes_in_one_message():
    level, message, _ = status(tally(5.0, 0, ignored(1, 2, 0, 0, 2)), tally(4.0))
    assert level == diagnostics.WARN
    assert message == ('no valid steering input since start-up (5.0 s); 5 steering inputs '
                       'ignored since the last report: 1 non-finite angle, 2 name/position '
                       'length mismatch, 2 road-wheel angle beyond reach')


@pytest.mark.parametrize('before_ns', [0, START])
def test_a_clock_that_does_not_run(before_ns):
    now = Tally(0, 4, NONE_IGNORED, NO_WRENCH_IGNORED)
    level, message, values = input_status(now, now._replace(time_ns=before_ns), 0, 0, 1.0,
                                          False)
    assert level == diagnostics.WARN
    assert 'no /clock has arrived' in message
    values = dict(values)
    assert values['input rate (Hz)'] == 'unknown'
    assert values['age of the last input (s)'] == 'unknown'


def test_rate_is_unknown_over_the_period_in_which_the_clock_started():
    values = status(tally(1.0, 5), Tally(0, 0, NONE_IGNORED, NO_WRENCH_IGNORED),
                    last_input_s=0.9)[2]
    assert values['input rate (Hz)'] == 'unknown'


def test_a_jump_back_of_the_clock_warns_once():
    now, before = tally(2.0, 150), tally(1.0, 50)
    level, message, _ = input_status(now, before, START + int(1.9 * S), START, 1.0, True,
                                     clock_jump=-9.5)
    assert level == diagnostics.WARN
    assert message == ('the node clock jumped back 9.500 s since the last report (a replayed '
                       'bag starting over?): input ages restart from the jump')
    level, message, _ = input_status(now, before, START + int(1.9 * S), START, 1.0, True)
    assert (level, message) == (diagnostics.OK, 'valid steering inputs arriving')


def test_last_input_time_places_the_input_between_the_reports():
    # A quarter of the steady time between the reports: a quarter of the node clock's.
    assert diagnostics.last_input_time(2_000, 1_000, 500, 100, 200, 0) == 1_250
    # Steady times beyond the reports are clamped to them.
    assert diagnostics.last_input_time(2_000, 1_000, 500, 100, 900, 0) == 2_000
    assert diagnostics.last_input_time(2_000, 1_000, 500, 100, 50, 0) == 1_000
    # The clock started since (before 0) or jumped back (before after now): its age in steady
    # time, from the jump at most.
    assert diagnostics.last_input_time(2_000, 0, 500, 100, 200, 0) == 1_700
    assert diagnostics.last_input_time(2_000, 3_000, 500, 100, 200, 1_900) == 1_900
