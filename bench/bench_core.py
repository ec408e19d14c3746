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

* array: solve(geometry, delta) for an array of angles, into fresh outputs and into the outputs
  of an earlier call (out=), both against the floor np.sin(delta) + np.cos(delta) on the same
  array into fresh outputs;
* scalar: solve(geometry, delta) for one float at a time, and solve_float(geometry, delta), what
  the node calls;
* axle: axle.solve_axle of the default axle (config/axle.yaml) on an array of as many
  steering-wheel angles over its reach, against the one-wheel solve of the same run (two wheels
  plus the linkage), and on one float at a time.

The array timings alternate within each repetition, and all their repetitions come before the
floats' (which alternate likewise). Every figure is the median of the repetitions. Results are
freed outside the timed calls.

    python bench/bench_core.py
"""

import math
import statistics
import time

import numpy as np
from steer_tyre_kinematics.axle import solve_axle
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.kinematics import solve_float
from steer_tyre_kinematics.parameters import AXLE_DEFAULTS
from steer_tyre_kinematics.parameters import axle_from_parameters

GEOMETRY = KingpinGeometry(math.radians(-5.0), math.radians(13.0), 0.03, -0.02, 0.3)
AXLE = axle_from_parameters(AXLE_DEFAULTS)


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

    {'array': {'angles', 'solve_ms', 'floor_ms', 'ratio', 'states_per_s', 'solve_reused_ms',
    'reused_ratio'}, 'scalar': {'calls', 'us_per_call', 'solve_float_us'}, 'axle': {'angles',
    'solve_axle_ms', 'ratio_to_wheel', 'us_per_call'}}: ratio = solve_ms / floor_ms for fresh
    outputs, reused_ratio = solve_reused_ms / floor_ms for solve(..., out=buffer) into the
    result of an earlier call; the array's angles spanning two turns each way, the floats one
    turn. us_per_call is solve() per float, solve_float_us solve_float(). ratio_to_wheel =
    solve_axle_ms / solve_ms; the axle's us_per_call is solve_axle() per float.
    """
    deltas = np.linspace(-2.0 * math.pi, 2.0 * math.pi, angles)
    floats = np.linspace(-math.pi, math.pi, scalar_calls).tolist()
    buffer = solve(GEOMETRY, deltas)
    thetas = np.linspace(*AXLE.reach, angles)
    axle_floats = np.linspace(*AXLE.reach, scalar_calls).tolist()

    def solve_axle_array():
        return solve_axle(AXLE, thetas)

    def solve_axle_each_float():
        for theta in axle_floats:
            solve_axle(AXLE, theta)

    def solve_array():
        return solve(GEOMETRY, deltas)

    def solve_reused():
        return solve(GEOMETRY, deltas, out=buffer)

    def floor():
        return np.sin(deltas), np.cos(deltas)

    def solve_each_float():
        for delta in floats:
            solve(GEOMETRY, delta)

    def solve_float_each():
        for delta in floats:
            solve_float(GEOMETRY, delta)

    # The arrays' repetitions first, then the floats': a loop of single-float solves leaves the
    # allocator in a state that slows the next large solve (up to a third here), whichever it is.
    arrays = (solve_array, floor, solve_reused, solve_axle_array)
    scalars = (solve_each_float, solve_float_each, solve_axle_each_float)
    times = {}
    for timed in (arrays, scalars):
        for function in timed:      # warm up: the geometry's terms, the allocator, BLAS
            function()
        for _ in range(repeats):
            for function in timed:
                times.setdefault(function, []).append(seconds(function))
    solve_s, floor_s, reused_s, axle_s, scalar_s, float_s, axle_scalar_s = (
        statistics.median(times[function]) for function in arrays + scalars)
    return {
        'array': {'angles': angles, 'solve_ms': solve_s * 1e3, 'floor_ms': floor_s * 1e3,
                  'ratio': solve_s / floor_s, 'states_per_s': angles / solve_s,
                  'solve_reused_ms': reused_s * 1e3, 'reused_ratio': reused_s / floor_s},
        'scalar': {'calls': scalar_calls, 'us_per_call': scalar_s / scalar_calls * 1e6,
                   'solve_float_us': float_s / scalar_calls * 1e6},
        'axle': {'angles': angles, 'solve_axle_ms': axle_s * 1e3,
                 'ratio_to_wheel': axle_s / solve_s,
                 'us_per_call': axle_scalar_s / scalar_calls * 1e6},
    }


def main():
    """Print the figures of measure() with its default settings."""
    figures = measure()
    array, scalar = figures['array'], figures['scalar']
    print(f"solve(geometry, array of {array['angles']} angles): {array['solve_ms']:.1f} ms, "
          f"{array['states_per_s']:.3g} states per second")
    print(f"floor np.sin + np.cos of the same array: {array['floor_ms']:.1f} ms; "
          f"solve / floor = {array['ratio']:.2f}")
    print(f"solve(geometry, same array, out=earlier result): {array['solve_reused_ms']:.1f} ms; "
          f"solve / floor = {array['reused_ratio']:.2f}")
    print(f"solve(geometry, float): {scalar['us_per_call']:.2f} us per call; "
          f"solve_float(geometry, float): {scalar['solve_float_us']:.2f} us per call "
          f"({scalar['calls']} calls each)")
    axle = figures['axle']
    print(f"solve_axle(default axle, array of {axle['angles']} steering-wheel angles): "
          f"{axle['solve_axle_ms']:.1f} ms, {axle['ratio_to_wheel']:.2f}x the one-wheel solve; "
          f"one float: {axle['us_per_call']:.2f} us per call")


if __name__ == '__main__':
    main()
