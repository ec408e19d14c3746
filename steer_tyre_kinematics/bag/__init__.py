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
Offline node: turn a recorded steering bag into the bag of the outputs the node would publish.

The library is convert() (and BagError); the command line is steer_tyre_bag
(bag.command.main). Split by concern as rosbags is: cdr (encoders and decoders), storage (the
bulk writers, the only code on rosbags internals), conversion (steering input, convert(),
summary) and command (the command line). Needs the bag extra: rosbags.
"""

from .conversion import BagError
from .conversion import convert

__all__ = ['BagError', 'convert']
