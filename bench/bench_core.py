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

"""Time the kinematics core: solve() per float call, and states per second for an array."""

import math
import time

import numpy as np
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import solve

SCALAR_CALLS = 20000
ARRAY_ANGLES = 1_000_000
REPEATS = 5


def best_time(function, repeats=REPEATS):
    """Return the shortest wall time, s, of repeats calls of function()."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    geometry = KingpinGeometry(math.radians(-5.0), math.radians(13.0), 0.03, -0.02, 0.3)
    scalar_angles = [float(angle) for angle in np.linspace(-math.pi, math.pi, SCALAR_CALLS)]
    array_angles = np.linspace(-2.0 * math.pi, 2.0 * math.pi, ARRAY_ANGLES)

    def solve_each_float():
        for angle in scalar_angles:
            solve(geometry, angle)

    scalar_seconds = best_time(solve_each_float)
    array_seconds = best_time(lambda: solve(geometry, array_angles))
    print(f'solve(geometry, float): {scalar_seconds / SCALAR_CALLS * 1e6:.2f} us per call '
          f'(best of {REPEATS} runs of {SCALAR_CALLS} calls)')
    print(f'solve(geometry, array of {ARRAY_ANGLES} angles): {array_seconds * 1e3:.1f} ms, '
          f'{ARRAY_ANGLES / array_seconds:.3g} states per second (best of {REPEATS} runs)')


if __name__ == '__main__':
    main()
