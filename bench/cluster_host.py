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
Host a Dask LocalCluster for bench_fleet.py as another Python program would: an analysis script.

It imports matplotlib.pyplot at its top, as such a script does, and its workers, being spawned,
import its main module again, so their heaps hold what it holds (a worker's heap is what each
full garbage collection visits). Starts WORKERS single-threaded worker processes on 127.0.0.1
(no dashboard), prints the scheduler's address on stdout, then serves until stdin closes.

Usage: python bench/cluster_host.py [WORKERS]
"""

import sys

from distributed import LocalCluster
import matplotlib.pyplot  # noqa: F401 what an analysis script holds


def main():
    workers = int(sys.argv[1]) if len(sys.argv) > 1 else 2
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      host='127.0.0.1', dashboard_address=None) as cluster:
        print(cluster.scheduler_address, flush=True)
        sys.stdin.read()


if __name__ == '__main__':
    main()
