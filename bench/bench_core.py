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
Time the kinematics core against a floor measured in the same run.

* array: solve(geometry, delta) for an array of angles, against the floor np.sin(delta) +
  np.cos(delta) on the same array, each solve followed by a floor;
* scalar: solve(geometry, delta) for one float at a time, as the node calls it.

Every figure is the median of the repetitions. Results are freed outside the timed calls.

    python bench/bench_core.py
"""

import math
import statistics
import time

import numpy as np
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import solve

GEOMETRY = KingpinGeometry(math.radians(-5.0), math.radians(13.0), 0.03, -0.02, 0.3)


def seconds(function):
    """Return the wall time, s, of function(); its result is freed after the clock stops."""
    start = time.perf_counter()
    result = function()
    elapsed = time.perf_counter() - start
    del result
    return elapsed


def measure(repeats=5, angles=1_000_000, scalar_calls=20_000):
    """
    Return the core's figures, each the median of repeats repetitions.

    {'array': {'angles', 'solve_ms', 'floor_ms', 'ratio', 'states_per_s'},
    'scalar': {'calls', 'us_per_call'}}: ratio = solve_ms / floor_ms, the array's angles spanning
    two turns each way, the floats one turn.
    """
    deltas = np.linspace(-2.0 * math.pi, 2.0 * math.pi, angles)
    floats = np.linspace(-math.pi, math.pi, scalar_calls).tolist()

    def solve_array():
        return solve(GEOMETRY, deltas)

    def floor():
        return np.sin(deltas), np.cos(deltas)

    def solve_each_float():
        for delta in floats:
            solve(GEOMETRY, delta)

    solve_array(), floor()      # warm up: the geometry's terms, the allocator, BLAS
    solve_times, floor_times, scalar_times = [], [], []
    for _ in range(repeats):
        solve_times.append(seconds(solve_array))
        floor_times.append(seconds(floor))
        scalar_times.append(seconds(solve_each_float))
    solve_s, floor_s = statistics.median(solve_times), statistics.median(floor_times)
    return {
        'array': {'angles': angles, 'solve_ms': solve_s * 1e3, 'floor_ms': floor_s * 1e3,
                  'ratio': solve_s / floor_s, 'states_per_s': angles / solve_s},
        'scalar': {'calls': scalar_calls,
                   'us_per_call': statistics.median(scalar_times) / scalar_calls * 1e6},
    }


def main():
    """Print the figures of measure() with its default settings."""
    figures = measure()
    array, scalar = figures['array'], figures['scalar']
    print(f"solve(geometry, array of {array['angles']} angles): {array['solve_ms']:.1f} ms, "
          f"{array['states_per_s']:.3g} states per second")
    print(f"floor np.sin + np.cos of the same array: {array['floor_ms']:.1f} ms; "
          f"solve / floor = {array['ratio']:.2f}")
    print(f"solve(geometry, float): {scalar['us_per_call']:.2f} us per call "
          f"({scalar['calls']} calls)")


if __name__ == '__main__':
    main()
