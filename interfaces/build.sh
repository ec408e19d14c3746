#!/bin/bash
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

# Usage: interfaces/build.sh VENV
#
# Builds each interface package of this directory (tf2_msgs, ackermann_msgs) from its message
# definitions with the rosidl generators and installs it into the venv VENV, but only where
# VENV's Python cannot import it: a ROS installation's own package is never shadowed. It needs
# cmake and a C and C++ compiler; without them it says so in one line and exits 1. Builds go to
# VENV/interfaces-build, which VENV's COLCON_IGNORE keeps out of colcon's crawl, as
# interfaces/COLCON_IGNORE keeps these packages out of a workspace's.
set -euo pipefail

venv=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
python="$venv/bin/python"

missing=()
for package in tf2_msgs ackermann_msgs; do
    "$python" -c "import $package.msg" 2>/dev/null || missing+=("$package")
done
[ ${#missing[@]} -eq 0 ] && exit 0

for tool in cmake cc c++; do
    if ! command -v "$tool" >/dev/null; then
        echo "interfaces/build.sh: building ${missing[*]} needs $tool, which is not on the PATH" \
             "(Debian: apt-get install cmake g++)" >&2
        exit 1
    fi
done

export AMENT_PREFIX_PATH="$venv" CMAKE_PREFIX_PATH="$venv" PATH="$venv/bin:$PATH"
for package in "${missing[@]}"; do
    build="$venv/interfaces-build/$package"
    log="$build.log"
    mkdir -p "$build"
    if ! { cmake -S "$here/$package" -B "$build" -DCMAKE_INSTALL_PREFIX="$venv" \
               -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF \
               -DPython3_EXECUTABLE="$python" &&
           cmake --build "$build" --parallel 2 &&
           cmake --install "$build"; } >"$log" 2>&1; then
        echo "interfaces/build.sh: building $package failed, see $log" >&2
        exit 1
    fi
    "$python" -c "import $package.msg" ||
        { echo "interfaces/build.sh: $package was built but does not import" >&2; exit 1; }
done
