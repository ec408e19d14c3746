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

The library is convert() (and BagError), and for many bags convert_bag() (one bag into a
directory, never raising for the bag's own failure: BagOptions in, BagResult out) and
convert_bags() (many, in processes or on a Dask cluster); the command line is steer_tyre_bag
(bag.command.main). Split by concern as rosbags is: cdr (encoders and decoders), reading (the
input's messages in bulk, in rosbags' order), storage (the bulk writers, mcap CRCs and chunk
compression; with reading, the only code on rosbags internals), models (what a bag is
converted for: the wheel, or with --axle the steered axle), conversion (steering input,
convert(), summary), fleet (many bags) and command (the command line). Needs the bag
extra: rosbags, tqdm, zstandard and lz4; on a cluster the cluster extra too: dask and
distributed.
"""

from .conversion import BagError
from .conversion import convert
from .fleet import BagOptions
from .fleet import BagResult
from .fleet import convert_bag
from .fleet import convert_bags

__all__ = ['BagError', 'BagOptions', 'BagResult', 'convert', 'convert_bag', 'convert_bags']
