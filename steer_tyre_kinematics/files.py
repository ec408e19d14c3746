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

"""Files the tools share: atomic output, and the console scripts of this package."""

from contextlib import contextmanager
import os
import shutil
import sys
import tempfile


@contextmanager
def atomic_output(path):
    """
    Yield a binary stream that replaces path with what was written, only if the block succeeds.

    For a regular file (or a new one) the data goes to a temporary sibling, renamed over the file
    at the end; a symbolic link is followed, and the new file gets the permissions the umask
    gives. A path that is not a regular file (/dev/stdout, a pipe) is written directly.
    Raises OSError.
    """
    if os.path.exists(path) and not os.path.isfile(path):
        with open(path, 'wb') as stream:
            yield stream
        return
    target = os.path.realpath(path)
    descriptor, temporary = tempfile.mkstemp(
        dir=os.path.dirname(target), prefix='.' + os.path.basename(target) + '.', suffix='.tmp')
    try:
        with os.fdopen(descriptor, 'wb') as stream:
            yield stream
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)
        os.replace(temporary, target)
    except BaseException:
        os.unlink(temporary)
        raise


def write_atomically(path, text):
    """Write text (UTF-8) to path through atomic_output; raises OSError."""
    with atomic_output(path) as stream:
        stream.write(text.encode('utf-8'))


def find_executable(name):
    """Return the path of a console script: next to this Python, else on PATH."""
    beside_python = os.path.join(os.path.dirname(sys.executable), name)
    if os.access(beside_python, os.X_OK):
        return beside_python
    on_path = shutil.which(name)
    if on_path is None:
        raise FileNotFoundError(f'{name} is neither next to {sys.executable} nor on PATH')
    return on_path


def read_limited(path, limit):
    """
    Return the bytes of the file at path, which must hold at most limit bytes.

    Reads no more than limit + 1 bytes, so a huge file or an endless stream costs no more.
    Raises OSError, or ValueError naming the limit when the file holds more.
    """
    with open(path, 'rb') as stream:
        data = stream.read(limit + 1)
    if len(data) > limit:
        raise ValueError(f'{path} holds more than {limit} bytes')
    return data
