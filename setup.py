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

from glob import glob

from setuptools import find_packages
from setuptools import setup

package_name = 'steer_tyre_kinematics'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml') + glob('config/*.xml')
         + glob('config/*.urdf') + glob('config/*.xacro')),
    ],
    install_requires=['setuptools', 'numpy', 'PyYAML',
                      'urdfdom-py>=1.2.1,<2'],  # urdf.py: ROS's URDF parser, urdf_parser_py
    zip_safe=True,
    maintainer='steer_tyre_kinematics maintainers',
    maintainer_email='steer_tyre_kinematics@example.com',
    description='Exact kinematics of a road wheel steered about a tilted kingpin axis.',
    license='Apache-2.0',
    extras_require={
        'test': ['pytest', 'hypothesis',
                 'mcap>=1.6,<2',  # an independent reader that checks the bags' CRCs
                 'xacro>=2.2,<3'],  # expands the exported xacro macro as a user's robot does
        'bag': ['rosbags>=0.11.9,<0.12',  # bag.py extends rosbags 0.11's storage writers
                'tqdm>=4.70,<5',  # steer_tyre_bag's progress bars
                'zstandard>=0.26,<1', 'lz4>=4.4,<5'],  # --compression of mcap chunks
        'cluster': ['dask>=2026.8,<2027', 'distributed>=2026.8,<2027'],  # --scheduler
        'validation': ['mujoco', 'matplotlib'],
    },
    entry_points={
        'console_scripts': [
            'steer_tyre_node = steer_tyre_kinematics.node:main',
            'steer_axle_node = steer_tyre_kinematics.axle_node:main',
            'steer_tyre_demo = steer_tyre_kinematics.demo:main',
            'steer_tyre_bag = steer_tyre_kinematics.bag.command:main',
            'steer_tyre_sweep = steer_tyre_kinematics.sweep:main',
            'steer_tyre_urdf = steer_tyre_kinematics.urdf_command:main',
        ],
    },
)
