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
Test-wide settings: DDS stays on this machine, on a domain private to this test run.

And the hypothesis profiles: 'ci' (the default) tries a fixed number of examples per property,
derandomised, so that a run takes a bounded time and every run tries the same examples;
'thorough' tries many more, at random, to hunt for counterexamples:
STEER_TYRE_HYPOTHESIS_PROFILE=thorough pytest test/test_properties.py.
"""

import fcntl
import os
import signal
import tempfile

from hypothesis import HealthCheck
from hypothesis import settings


def _claim_private_domain():
    """Lock and return a ROS domain id no other test run on this machine holds."""
    for domain_id in range(1, 101):
        lock = open(os.path.join(tempfile.gettempdir(), f'steer_tyre_ros_domain_{domain_id}.lock'),
                    'w')
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            lock.close()
            continue
        return domain_id, lock
    raise RuntimeError('every ROS domain id from 1 to 100 is held by another test run')


# Set before any test imports rclpy, and inherited by every process a test starts; the lock is
# held for the life of this pytest process.
DOMAIN_ID, _DOMAIN_LOCK = _claim_private_domain()
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.pop('ROS_LOCALHOST_ONLY', None)
os.environ['ROS_DOMAIN_ID'] = str(DOMAIN_ID)

# A shell without job control starts background commands with SIGINT ignored, and ignored
# signals stay ignored across exec: the tools the tests interrupt with SIGINT would not hear it.
# Python's own handler is reset to the default in every program the tests start.
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)

settings.register_profile('ci', max_examples=200, deadline=None, derandomize=True,
                          database=None, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile('thorough', max_examples=20_000, deadline=None, database=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get('STEER_TYRE_HYPOTHESIS_PROFILE', 'ci'))
