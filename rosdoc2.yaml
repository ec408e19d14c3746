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

## rosdoc2's configuration (package.xml exports it): how docs.ros.org builds this package's
## documentation, with `rosdoc2 build --package-path .` (`make rosdoc2` runs it).
type: 'rosdoc2 config'
version: 1

---

settings:
    ## The Python package, from which rosdoc2 runs sphinx-apidoc; its .rst pages are not read,
    ## doc/api.md is the API page (doc/conf.py says why).
    python_source: 'steer_tyre_kinematics'
    ## A Python package: no C/C++ API to run doxygen on.
    always_run_doxygen: false
builders:
    ## The site of doc/ (doc/conf.py, doc/index.md), as `make docs` builds it.
    - sphinx: {
        name: 'steer_tyre_kinematics',
        sphinx_sourcedir: 'doc',
        output_dir: ''
    }
