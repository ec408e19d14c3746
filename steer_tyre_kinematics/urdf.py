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
A steered wheel's geometry from the vehicle's URDF, in the paper's terms, placed in a frame B.

Pure: urdf_parser_py (ROS's own URDF parser, the registry's urdfdom-py) and numpy; no rclpy, no
files. wheel_from_urdf and axle_from_urdf take the URDF text and joint names and give the wheel
node's (or the axle node's) geometry parameters, exactly, and where frame C (or A) lies in B;
state_in_base moves a wheel state's positions from C to B, and axle_geometry places an axle's
wheels in A where the URDF has them. The other way, description_from_parameters (and
wheel_description, axle_description) writes the URDF text, or a xacro macro, of a wheel's or an
axle's geometry, which wheel_from_urdf and axle_from_urdf read back (the export, at the end).

Frames: B is a link of the URDF (REP-103: x forward, y left, z up), by default ``base_link``
if the URDF has it, else its root. Every joint is at rest (position 0), the steering joint
included: what the URDF draws with every joint at zero is the unsteered car. Frame C has B's
axes and its origin at the wheel centre at zero steer; the axle's frame A has B's axes and its
origin midway between the two wheel centres.

What is read, in B:

* the kingpin: the steering joint's axis line (its origin and axis). u is the axis pointing up;
  the joint position is q = +delta where the URDF axis points up and q = -delta where it points
  down (delta keeps the paper's sign: positive steers left). phi = atan2(u1, u3) and
  theta = atan2(-u2, u3) invert eq. (2) exactly.
* the wheel: the cylinder (collision, else visual) of the wheel link, through any chain of
  fixed, revolute, continuous and prismatic joints at 0 below the steering joint's child: its
  centre is the wheel centre, its radius R_w, its length the wheel width and its axis the spin
  axis y_w, taken pointing left (+y of B).
* the mounting: static camber gamma0 = asin(y_w . z) and static toe tau0 = atan2(-y_wx, y_wy),
  the package's camber and road-wheel angle at delta = 0 (kinematics.py's signs). Angles within
  ROUND_OFF (1e-14 rad) of zero are zero: the round-off of rotated frames.
* the ground: the plane through the lowest point of the mounted disc at zero steer,
  z_c = -R_w cos(gamma0); the kingpin meets it at P = (s_a, s_b, -R_w cos(gamma0)) (eq. 3).

Without wheel_link, the wheel is the link below the steering joint's child whose cylinder's axis
lies within 45 deg of B's y axis and whose radius is the largest (hinge links with small decoy
cylinders are common); two different links with that largest radius are an ambiguity, refused
naming both.

Whatever the model cannot represent or the text does not say is a UrdfError (a ValueError) of
one line naming the joint or link: malformed XML, text over 10 MB or not UTF-8, a missing joint
or link, a loop or two roots, a steering joint that is not revolute or continuous, an axis of
zero length or horizontal, a non-finite number, a wheel without a cylinder or not below the
joint, unequal radii or both wheels on one side of an axle.
"""

from collections import Counter
from collections import deque
from dataclasses import replace
import math
import re
import threading
from typing import NamedTuple
from xml.sax.saxutils import escape as xml_escape

from lxml import etree
import numpy as np
from urdf_parser_py import urdf as urdf_model
from urdf_parser_py.xml_reflection import core as xml_reflection

from .axle import solve_axle
from .parameters import axle_from_parameters
from .parameters import AXLE_TABLE
from .parameters import CONFIG_COMMAND
from .parameters import CONFIG_FILES
from .parameters import geometry_from_parameters
from .parameters import ParameterError

# The largest description taken, in bytes of UTF-8.
MAX_DESCRIPTION_BYTES = 10 * 1024 * 1024
STEERING_JOINT_TYPES = ('revolute', 'continuous')
# Joints between the steering joint's child and the wheel link, each at position 0.
WHEEL_CHAIN_JOINT_TYPES = ('fixed', 'revolute', 'continuous', 'prismatic')
# A wheel cylinder's axis lies within this angle of B's y axis.
SPIN_AXIS_CONE = math.radians(45.0)
# The wheel geometry parameters a URDF gives, as parameters.py names them.
WHEEL_PARAMETERS = ('caster_angle', 'lean_angle', 'kingpin_offset_x', 'kingpin_offset_y',
                    'wheel_radius', 'static_camber', 'static_toe')
# Per axle wheel (left. and right.); the axle's track and wheel_radius come beside them.
AXLE_SIDE_PARAMETERS = WHEEL_PARAMETERS[:4] + WHEEL_PARAMETERS[5:]

# Angles (rad) closer to zero than this are the round-off of rotated frames (an rpy of
# 1.5707963267948966 leaves 6e-17 rad) and are zero, so that an upright wheel is upright.
ROUND_OFF = 1e-14

# The kinematics.WheelState fields that are positions: in C, and in B with origin added.
POSITION_FIELDS = ('wheel_center', 'contact_point', 'original_contact_point')

# urdf_parser_py reports unknown tags through this module-wide hook; parsing swaps it.
_PARSER_HOOK = threading.Lock()
# Elements of this namespace make a description xacro, to be expanded first.
_XACRO = '{http://www.ros.org/wiki/xacro}'


class UrdfError(ValueError):
    """A URDF that does not parse or does not fit the model; the message is one line."""


class UrdfWheel(NamedTuple):
    """One steered wheel derived from a URDF, its positions in frame B."""

    base_frame: str
    steering_joint: str
    wheel_link: str
    joint_sign: float
    """+1.0: q = +delta (the URDF axis points up in B); -1.0: q = -delta."""
    joint_limits: tuple
    """(lower, upper) of the joint position q, rad; (-inf, inf) for a continuous joint."""
    steering_limits: tuple
    """The same limits as delta, rad, (low, high)."""
    origin: tuple
    """(x, y, z), m, in B: frame C's origin, the wheel centre at q = 0."""
    wheel_width: float
    """The cylinder's length, m."""
    parameters: dict
    """The wheel node's geometry parameters (WHEEL_PARAMETERS), floats in SI units."""
    geometry: object
    """The kinematics.KingpinGeometry of these parameters."""
    knuckle_link: str
    """The steering joint's child link: it turns with the steering, not with the spin."""
    knuckle_pose: tuple
    """(translation (x, y, z), m, rotation as three rows): the knuckle link's frame in B at
    q = 0, the steering joint's frame; its origin lies on the kingpin."""
    links: frozenset
    """The names of every link of the URDF: frames robot_state_publisher publishes."""


class UrdfAxle(NamedTuple):
    """A steered axle derived from a URDF: two wheels and frame A, positions in B."""

    base_frame: str
    left: UrdfWheel
    """The wheel on +y of B (REP-103), whatever its joint is called."""
    right: UrdfWheel
    origin: tuple
    """(x, y, z), m, in B: frame A's origin, midway between the two wheel centres."""
    track: float
    """y_L - y_R of the two wheel centres, m."""
    parameters: dict
    """The axle node's geometry parameters: track, wheel_radius, left.* and right.*."""


def state_in_base(state, origin):
    """
    Return a kinematics.WheelState with its positions (POSITION_FIELDS) in B instead of C.

    origin: (x, y, z), m, of C's origin in B (UrdfWheel.origin); C has B's axes, so the
    orientations and every angle stay as they are. A state of solve_float (tuples) gives
    tuples, an array state arrays.
    """
    if isinstance(state.wheel_center, tuple):
        return state._replace(**{name: tuple(c + o for c, o in zip(getattr(state, name), origin))
                                 for name in POSITION_FIELDS})
    return state._replace(**{name: getattr(state, name) + np.array(origin)
                             for name in POSITION_FIELDS})


def parse_description(description):
    """
    Return the urdf_parser_py Robot of a URDF text (str, or bytes of UTF-8), checked as a tree.

    Raises UrdfError: more than MAX_DESCRIPTION_BYTES, not UTF-8, not well-formed XML, not a
    URDF, two links or joints of one name, a joint naming a link the URDF lacks, a link that is
    the child of two joints, two roots or none, links not reachable from the root (a loop).
    The <transmission> and <gazebo> elements are not read (urdf_parser_py rejects the
    pre-Indigo transmissions that real files still have); urdf_parser_py's warnings (unknown
    tags) are dropped, not printed.
    """
    if isinstance(description, str):
        try:
            description = description.encode('utf-8')
        except UnicodeEncodeError:
            raise UrdfError('the robot description is not UTF-8 text') from None
    elif isinstance(description, (bytes, bytearray)):
        try:
            bytes(description).decode('utf-8')
        except UnicodeDecodeError:
            raise UrdfError('the robot description is not UTF-8 text') from None
    else:
        raise UrdfError(f'the robot description must be text, got {type(description).__name__}')
    if len(description) > MAX_DESCRIPTION_BYTES:
        raise UrdfError(f'the robot description is {len(description)} bytes, more than the '
                        f'{MAX_DESCRIPTION_BYTES} taken')
    if not description.strip():
        raise UrdfError('the robot description is empty')
    # No entities resolved, nothing fetched: the text is all there is. (A parser of its own:
    # lxml's parsers are not for sharing between threads.)
    parser = etree.XMLParser(resolve_entities=False, no_network=True, remove_comments=True)
    try:
        root = etree.fromstring(bytes(description), parser)
    except etree.XMLSyntaxError as error:
        raise UrdfError(f'the robot description is not well-formed XML: {_one_line(error)}') \
            from None
    if any(isinstance(element.tag, str) and element.tag.startswith(_XACRO)
           for element in root.iter()):
        raise UrdfError('the robot description is xacro, not URDF: expand it first '
                        '(xacro ROBOT.urdf.xacro > ROBOT.urdf)')
    for element in root.findall('transmission') + root.findall('gazebo'):
        root.remove(element)
    with _PARSER_HOOK:
        hook, xml_reflection.on_error = xml_reflection.on_error, _ignored
        try:
            robot = urdf_model.URDF.from_xml(
                root, xml_reflection.Path(root.tag, tree=etree.ElementTree(root)))
        except Exception as error:    # the reflection raises whatever its checks raise
            raise UrdfError(f'the robot description is not a URDF: {_one_line(error)}') from None
        finally:
            xml_reflection.on_error = hook
    _check_tree(robot)
    return robot


def _ignored(message):
    """Drop one of urdf_parser_py's warnings."""


def _one_line(error):
    """Return an exception's message on one line, or its type's name when it has none."""
    return ' '.join(str(error).split()) or type(error).__name__


def _check_tree(robot):
    """Raise UrdfError unless the links and joints of robot form one tree."""
    for kind, items in (('link', robot.links), ('joint', robot.joints)):
        names = [item.name for item in items]
        if any(not isinstance(name, str) or not name for name in names):
            raise UrdfError(f'a {kind} of the URDF has no name')
        repeated = sorted(name for name, count in Counter(names).items() if count > 1)
        if repeated:
            raise UrdfError(f'two {kind}s are named {repeated[0]!r}')
    links = {link.name for link in robot.links}
    parents = {}
    for joint in robot.joints:
        for role, link in (('parent', joint.parent), ('child', joint.child)):
            if link not in links:
                raise UrdfError(f'joint {joint.name!r}: its {role} link {link!r} is not in the '
                                'URDF')
        if joint.child in parents:
            raise UrdfError(f'link {joint.child!r} is the child of two joints, '
                            f'{parents[joint.child]!r} and {joint.name!r} (a URDF is a tree)')
        parents[joint.child] = joint.name
    roots = [link.name for link in robot.links if link.name not in parents]
    if len(roots) > 1:
        raise UrdfError(f'the URDF has {len(roots)} roots ({", ".join(map(repr, roots[:3]))}'
                        f'{", ..." if len(roots) > 3 else ""}): its links must form one tree')
    if not roots:
        raise UrdfError('the URDF has no root link: its joints form a loop')
    reached = _descendants(robot, roots[0], None)
    unreached = [link.name for link in robot.links if link.name not in reached]
    if unreached:
        raise UrdfError(f'link {unreached[0]!r} is not below the root {roots[0]!r}: its joints '
                        'form a loop')


def _descendants(robot, link, joint_types):
    """
    Return {link: the joint above it} of link (None) and every link below it, breadth first.

    joint_types: the joint types followed (None: every type). Parents come before their
    children in the mapping's order.
    """
    above, queue = {link: None}, deque([link])
    children = {}
    for joint in robot.joints:
        children.setdefault(joint.parent, []).append(joint)
    while queue:
        parent = queue.popleft()
        for joint in children.get(parent, ()):
            if (joint_types is None or joint.type in joint_types) and joint.child not in above:
                above[joint.child] = joint
                queue.append(joint.child)
    return above


def _finite_vector(values, what, length=3):
    """Return values as a float array of length, or raise UrdfError naming what."""
    try:
        vector = np.array(values, dtype=float)
    except (TypeError, ValueError):
        raise UrdfError(f'{what} is not {length} numbers') from None
    if vector.shape != (length,):
        raise UrdfError(f'{what} is not {length} numbers')
    if not np.isfinite(vector).all():
        raise UrdfError(f'{what} is not finite: {" ".join(map(repr, vector.tolist()))}')
    return vector


def rotation_from_rpy(roll, pitch, yaw):
    """Return the URDF's rotation of fixed-axis roll, pitch, yaw, rad: Rz(y) Ry(p) Rx(r)."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _origin_transform(origin, what):
    """Return the 4x4 transform of a urdf_parser_py Pose (None: identity); what names its owner."""
    transform = np.eye(4)
    if origin is None:
        return transform
    xyz = _finite_vector(origin.xyz if origin.xyz is not None else (0.0, 0.0, 0.0),
                         f'{what}: origin xyz')
    rpy = _finite_vector(origin.rpy if origin.rpy is not None else (0.0, 0.0, 0.0),
                         f'{what}: origin rpy')
    transform[:3, :3] = rotation_from_rpy(*rpy)
    transform[:3, 3] = xyz
    return transform


def _chain_transform(joints):
    """Return the 4x4 transform across a chain of joints, each at position 0."""
    transform = np.eye(4)
    for joint in joints:
        transform = transform @ _origin_transform(joint.origin, f'joint {joint.name!r}')
    return transform


def _pose_in_root(robot, link):
    """Return the 4x4 pose of link in the URDF's root at rest."""
    parents = {joint.child: joint for joint in robot.joints}
    chain = []
    while link in parents:
        chain.append(parents[link])
        link = parents[link].parent
    return _chain_transform(reversed(chain))


def default_base_frame(robot):
    """Return 'base_link' if the URDF has it, else its root link."""
    links = {link.name for link in robot.links}
    return 'base_link' if 'base_link' in links else robot.get_root()


def _base_frame(robot, base_frame):
    """Return the base frame's name, checked, and its 4x4 pose in the root."""
    if base_frame is None:
        base_frame = default_base_frame(robot)
    if base_frame not in robot.link_map:
        raise UrdfError(f'base frame {base_frame!r} is not a link of the URDF')
    return base_frame, _pose_in_root(robot, base_frame)


def _cylinder(link):
    """
    Return (origin 4x4, radius, length) of a link's largest cylinder, or None without one.

    Its collision cylinders if it has any, else its visual ones; the radius and length in m.
    """
    for elements in (link.collisions, link.visuals):
        cylinders = [element for element in elements
                     if isinstance(element.geometry, urdf_model.Cylinder)]
        for element in cylinders:
            for name in ('radius', 'length'):
                if not _size(getattr(element.geometry, name)) > 0.0:
                    raise UrdfError(f'link {link.name!r}: its cylinder {name} must be a finite '
                                    f'number > 0 m, got {getattr(element.geometry, name)!r}')
        if cylinders:
            widest = max(cylinders, key=lambda element: element.geometry.radius)
            return (_origin_transform(widest.origin, f'link {link.name!r} cylinder'),
                    float(widest.geometry.radius), float(widest.geometry.length))
    return None


def _size(value):
    """Return a cylinder dimension as a float; NaN when it is not a finite number."""
    try:
        value = float(value)
    except (TypeError, ValueError):
        return math.nan
    return value if math.isfinite(value) else math.nan


def _steering_joint(robot, name):
    """Return the steering joint, checked: present, revolute or continuous."""
    joint = robot.joint_map.get(name)
    if joint is None:
        raise UrdfError(f'steering joint {name!r} is not a joint of the URDF')
    if joint.type not in STEERING_JOINT_TYPES:
        raise UrdfError(f'steering joint {name!r} is {joint.type}: it must be revolute or '
                        'continuous to steer')
    return joint


def _joint_limits(joint):
    """Return (lower, upper) of the steering joint's position, rad, checked."""
    if joint.type == 'continuous':
        return (-math.inf, math.inf)
    if joint.limit is None:
        raise UrdfError(f'steering joint {joint.name!r} is revolute without <limit>')
    lower, upper = _finite_vector((joint.limit.lower, joint.limit.upper),
                                  f'steering joint {joint.name!r}: limit lower, upper', 2)
    if not lower < upper:
        raise UrdfError(f'steering joint {joint.name!r}: its limits [{lower!r}, {upper!r}] rad '
                        'leave it no motion')
    return (float(lower), float(upper))


def _pose_below(above, link, poses):
    """
    Return the 4x4 pose of link in the top link of _descendants' mapping above, at rest.

    poses: {link: pose} of those worked out before, which this extends: each link's once.
    """
    chain = []
    while link not in poses and above[link] is not None:
        chain.append(above[link])
        link = above[link].parent
    pose = poses.get(link, np.eye(4))
    for joint in reversed(chain):
        pose = pose @ _origin_transform(joint.origin, f'joint {joint.name!r}')
        poses[joint.child] = pose
    return pose


def _wheel_cylinder(robot, joint, base_pose, wheel_link):
    """
    Return ((link, 4x4 of its cylinder in B, radius, length), 4x4 of the joint frame in B).

    The wheel link is wheel_link, checked, or (None) the module docstring's choice below the
    steering joint; every joint at 0. Raises UrdfError.
    """
    below = _descendants(robot, joint.child, WHEEL_CHAIN_JOINT_TYPES)
    if wheel_link is not None:
        if wheel_link not in robot.link_map:
            raise UrdfError(f'wheel link {wheel_link!r} is not a link of the URDF')
        if wheel_link not in below:
            raise UrdfError(f'wheel link {wheel_link!r} does not turn with steering joint '
                            f'{joint.name!r}: it is not below it through fixed, revolute, '
                            'continuous or prismatic joints')
        links = [wheel_link]
    else:
        links = list(below)
    joint_pose = np.linalg.solve(base_pose, _pose_in_root(robot, joint.parent)) @ \
        _origin_transform(joint.origin, f'joint {joint.name!r}')
    candidates, poses = [], {}
    for link in links:
        cylinder = _cylinder(robot.link_map[link])
        if cylinder is None:
            if wheel_link is not None:
                raise UrdfError(f'wheel link {link!r} has no cylinder, collision or visual, to '
                                'give the wheel radius')
            continue
        origin, radius, length = cylinder
        transform = joint_pose @ _pose_below(below, link, poses) @ origin
        spin = transform[:3, 2]
        if abs(spin[1]) >= math.cos(SPIN_AXIS_CONE):
            candidates.append((link, transform, radius, length))
        elif wheel_link is not None:
            raise UrdfError(f'wheel link {link!r}: its cylinder axis '
                            f'({", ".join(f"{c:.6g}" for c in spin)}) in B is more than '
                            f'{math.degrees(SPIN_AXIS_CONE):g} deg from the y axis: not a '
                            "wheel's spin axis")
    if not candidates:
        raise UrdfError(f'steering joint {joint.name!r}: no link below it has a cylinder whose '
                        'axis is within 45 deg of the y axis (a wheel); name it with wheel_link')
    largest = max(radius for _, _, radius, _ in candidates)
    widest = [candidate for candidate in candidates if candidate[2] == largest]
    if len(widest) > 1:
        raise UrdfError(f'steering joint {joint.name!r}: links {widest[0][0]!r} and '
                        f'{widest[1][0]!r} both have the largest wheel cylinder, radius '
                        f'{largest!r} m; name the wheel with wheel_link')
    return widest[0], joint_pose


def _kingpin(joint, joint_pose):
    """Return (u, a point on the kingpin, joint sign) in B from the steering joint's axis line."""
    axis = _finite_vector(joint.axis if joint.axis is not None else (1.0, 0.0, 0.0),
                          f'steering joint {joint.name!r}: axis')
    norm = float(np.linalg.norm(axis))
    if norm == 0.0:
        raise UrdfError(f'steering joint {joint.name!r}: its axis has zero length')
    direction = joint_pose[:3, :3] @ (axis / norm)
    if direction[2] == 0.0:
        default = ' (it has no <axis>: the URDF default, 1 0 0)' if joint.axis is None else ''
        raise UrdfError(f'steering joint {joint.name!r}: its axis is horizontal in B{default}; '
                        'a kingpin must point up or down')
    sign = 1.0 if direction[2] > 0.0 else -1.0
    return sign * direction, joint_pose[:3, 3], sign


def wheel_parameters(axis, axis_point, centre, spin_axis, radius):
    """
    Return the WHEEL_PARAMETERS of a kingpin and a mounted wheel disc, all in B.

    axis: u, the kingpin unit vector pointing up; axis_point: a point of the kingpin line, m;
    centre: the wheel centre, m (frame C's origin); spin_axis: y_w, a unit vector, pointing
    left; radius: R_w, m. phi, theta invert eq. (2); P is eq. (3) on the ground of the mounted
    disc, z_c = -R_w cos(gamma0).
    """
    u1, u2, u3 = (float(c) for c in axis)
    y1, y2, y3 = (float(c) for c in spin_axis)
    static_camber = math.atan2(y3, math.hypot(y1, y2))
    ground = -radius * math.cos(static_camber)
    k1, k2, k3 = (float(a - c) for a, c in zip(axis_point, centre))
    along = (ground - k3) / u3
    return {'caster_angle': _snapped(math.atan2(u1, u3)),
            'lean_angle': _snapped(math.atan2(-u2, u3)),
            'kingpin_offset_x': k1 + along * u1, 'kingpin_offset_y': k2 + along * u2,
            'wheel_radius': float(radius), 'static_camber': _snapped(static_camber),
            'static_toe': _snapped(math.atan2(-y1, y2))}


def _snapped(angle):
    """Return an angle (rad), or 0.0 within ROUND_OFF of zero (round-off of rotated frames)."""
    return 0.0 if abs(angle) < ROUND_OFF else angle


def _wheel(robot, steering_joint, wheel_link, base_frame, base_pose):
    """Return the UrdfWheel of one steering joint, its positions in the base frame."""
    joint = _steering_joint(robot, steering_joint)
    limits = _joint_limits(joint)
    (link, cylinder, radius, length), joint_pose = _wheel_cylinder(
        robot, joint, base_pose, wheel_link)
    axis, axis_point, sign = _kingpin(joint, joint_pose)
    spin = cylinder[:3, 2] / np.linalg.norm(cylinder[:3, 2])
    spin = spin if spin[1] > 0.0 else -spin
    centre = cylinder[:3, 3]
    parameters = wheel_parameters(axis, axis_point, centre, spin, radius)
    try:
        geometry = geometry_from_parameters(parameters)
    except ParameterError as error:
        raise UrdfError(f'steering joint {steering_joint!r} with wheel link {link!r}: '
                        f'{error}') from None
    steering_limits = tuple(sorted(sign * limit for limit in limits))
    knuckle_pose = (tuple(float(c) for c in joint_pose[:3, 3]),
                    tuple(tuple(float(c) for c in row) for row in joint_pose[:3, :3]))
    return UrdfWheel(base_frame, steering_joint, link, sign, limits, steering_limits,
                     tuple(float(c) for c in centre), float(length), parameters, geometry,
                     joint.child, knuckle_pose, frozenset(item.name for item in robot.links))


def wheel_from_urdf(description, steering_joint, wheel_link=None, base_frame=None):
    """
    Return the UrdfWheel of a steering joint of a URDF text (see the module docstring).

    steering_joint: the joint's name; wheel_link: the wheel link's (None: found below the
    joint); base_frame: the link of frame B (None: base_link, else the root). Raises UrdfError.
    """
    robot = parse_description(description)
    return _wheel(robot, steering_joint, wheel_link, *_base_frame(robot, base_frame))


def axle_from_urdf(description, left_joint, right_joint, left_wheel_link=None,
                   right_wheel_link=None, base_frame=None):
    """
    Return the UrdfAxle of two steering joints of a URDF text.

    Each wheel is wheel_from_urdf's; the one whose centre lies on +y of B is left, whatever the
    names say. Raises UrdfError when both wheels lie on one side, their radii differ, or one
    joint steers both.
    """
    robot = parse_description(description)
    base = _base_frame(robot, base_frame)
    if left_joint == right_joint:
        raise UrdfError(f'steering joint {left_joint!r} is given for both wheels')
    wheels = sorted((_wheel(robot, joint, link, *base) for joint, link in (
        (left_joint, left_wheel_link), (right_joint, right_wheel_link))),
        key=lambda wheel: -wheel.origin[1])
    left, right = wheels
    if not left.origin[1] > 0.0 > right.origin[1]:
        raise UrdfError(f'the wheels of {left.steering_joint!r} and {right.steering_joint!r} '
                        f'are at y = {left.origin[1]:.6g} and {right.origin[1]:.6g} m in '
                        f'{base[0]!r}: an axle has one wheel on each side (+y left)')
    radius = left.parameters['wheel_radius']
    if right.parameters['wheel_radius'] != radius:
        raise UrdfError(f'wheel links {left.wheel_link!r} and {right.wheel_link!r} have radii '
                        f'{radius!r} and {right.parameters["wheel_radius"]!r} m: an axle has '
                        'one wheel radius')
    origin = tuple(0.5 * (a + b) for a, b in zip(left.origin, right.origin))
    track = left.origin[1] - right.origin[1]
    parameters = {'track': track, 'wheel_radius': radius}
    for side, wheel in (('left', left), ('right', right)):
        parameters.update((f'{side}.{name}', wheel.parameters[name])
                          for name in AXLE_SIDE_PARAMETERS)
    return UrdfAxle(base[0], left, right, origin, track, parameters)


def axle_geometry(axle, values=None):
    """
    Return the axle.AxleGeometry of a UrdfAxle, with the linkage of the axle node's parameters.

    values: axle node parameter values for what a URDF does not give (linkage, wheelbase, rack
    and tie rods, ...; parameters.AXLE_DEFAULTS for those missing); the geometry parameters
    are the URDF's (UrdfAxle.parameters), and each AxleSide.origin is its wheel centre minus
    A's origin, exactly, instead of (0, +-track/2, 0): positions of solve_axle are then in A,
    and in B with UrdfAxle.origin added. Raises UrdfError naming the parameter that does not fit.
    """
    merged = dict(values or {})
    merged.update(axle.parameters)
    try:
        unplaced = axle_from_parameters(merged)
        left, right = (
            replace(side, origin=tuple(c - a for c, a in zip(wheel.origin, axle.origin)))
            for side, wheel in zip(unplaced.sides, (axle.left, axle.right)))
        geometry = replace(unplaced, left=left, right=right)
        geometry.reach, geometry.bicycle_angle_reach    # cached, as axle_from_parameters does
    except ValueError as error:     # ParameterError is one
        raise UrdfError(f'the axle of steering joints {axle.left.steering_joint!r} and '
                        f'{axle.right.steering_joint!r}: {error}') from None
    return geometry


# The export: a wheel's or an axle's geometry as a URDF (or a xacro macro) to view or simulate.

# A lone wheel's steering limits, delta in rad: a quarter turn each way about the kingpin,
# beyond any real lock (the wheel node itself has no limits). Narrow them in your robot.
WHEEL_STEERING_LIMITS = (-math.pi / 2.0, math.pi / 2.0)
# The steering joint's <limit> effort (N m) and velocity (rad/s), which URDF requires: not from
# the params, caps generous enough that a simulator does not clip a car's steering.
STEERING_EFFORT = 10000.0
STEERING_VELOCITY = 10.0
# The inertials, for simulators that drop links without one (Gazebo): the wheel a solid cylinder
# of this density, kg/m^3 (20 kg for a passenger car's wheel and tyre, R_w 0.3 m, width 0.2 m);
# the knuckle half the wheel's mass, a solid sphere of radius R_w / 3 at the wheel centre.
WHEEL_DENSITY = 350.0
KNUCKLE_MASS_RATIO = 0.5
# The radii, m, of the rack's and the tie rods' cylinders (drawn only).
RACK_RADIUS = 0.02
TIE_ROD_RADIUS = 0.01
# The names of one corner's links and joints, after the prefix (and left_ or right_).
CORNER_NAMES = ('steering_joint', 'knuckle', 'wheel_joint', 'wheel')
# The xacro macros' names.
WHEEL_MACRO = 'steer_tyre_wheel'
AXLE_MACRO = 'steer_tyre_axle'
# What a prefix may hold: characters that ROS names, XML attributes and xacro's params take as
# they are.
PREFIX_PATTERN = re.compile(r'[A-Za-z0-9_]*')


class _Names(NamedTuple):
    """How the export writes a name and the root: as text (URDF) or as xacro expressions."""

    prefix: str
    """Written before every name: the prefix (URDF) or ${prefix} (xacro)."""
    root: str
    """The root link (URDF) or ${parent} (xacro)."""

    def __call__(self, name):
        """Return a link or joint name with the prefix, escaped for an attribute."""
        return _attribute(self.prefix + name)


def _attribute(text):
    """Return text escaped for a double-quoted XML attribute."""
    return xml_escape(text, {'"': '&quot;'})


def _numbers(values):
    """Return floats as the URDF's space-separated list, each exact (repr)."""
    return ' '.join(repr(float(value)) for value in values)


def _origin(xyz, rpy=(0.0, 0.0, 0.0)):
    """Return an <origin> element."""
    return f'<origin xyz="{_numbers(xyz)}" rpy="{_numbers(rpy)}"/>'


def rpy_from_rotation(rotation):
    """Return the URDF rpy (rad) of a rotation matrix: the inverse of rotation_from_rpy."""
    return (math.atan2(rotation[2][1], rotation[2][2]),
            math.atan2(-rotation[2][0], math.hypot(rotation[0][0], rotation[1][0])),
            math.atan2(rotation[1][0], rotation[0][0]))


def _cylinder_inertia(mass, radius, length):
    """Return (ixx, iyy, izz), kg m^2, of a solid cylinder along z."""
    across = mass * (3.0 * radius ** 2 + length ** 2) / 12.0
    return (across, across, 0.5 * mass * radius ** 2)


def _inertial(mass, xyz, rpy, diagonal):
    """Return an <inertial> element of a mass (kg) and a diagonal inertia (kg m^2) at an origin."""
    ixx, iyy, izz = (repr(float(value)) for value in diagonal)
    return (f'<inertial>{_origin(xyz, rpy)}<mass value="{float(mass)!r}"/>'
            f'<inertia ixx="{ixx}" ixy="0.0" ixz="0.0" iyy="{iyy}" iyz="0.0" izz="{izz}"/>'
            '</inertial>')


def _corner(names, side, kingpin, origin, limits, wheel_width):
    """
    Return the lines of one wheel: its steering joint, knuckle, spin joint and wheel link.

    side: '' or 'left_'/'right_' before each name; kingpin: its KingpinGeometry in C; origin:
    C's origin in the root (x, y, z), m; limits: (low, high) of delta, rad. The steering joint's
    origin is P (eq. 3), the knuckle's frame has C's axes and its axis is u (eq. 2), pointing up:
    q = +delta. The wheel joint places frame W at zero steer: at the wheel centre, rotated by the
    mounting R0 = Rz(tau0) Rx(gamma0) (rpy gamma0, 0, tau0); the wheel spins about y_w, and its
    cylinder's axis (z) is y_w.
    """
    ground_point = [o + p for o, p in zip(origin, kingpin.ground_point)]
    centre = [-p for p in kingpin.ground_point]     # the wheel centre in the knuckle
    radius = kingpin.wheel_radius
    mounting = (kingpin.static_camber, 0.0, kingpin.static_toe)
    wheel_mass = WHEEL_DENSITY * math.pi * radius ** 2 * wheel_width
    knuckle_mass = KNUCKLE_MASS_RATIO * wheel_mass
    knuckle_inertia = (0.4 * knuckle_mass * (radius / 3.0) ** 2,) * 3     # a solid sphere
    wheel_inertia = _cylinder_inertia(wheel_mass, radius, wheel_width)
    spin_axis_along_z = (-math.pi / 2.0, 0.0, 0.0)     # the cylinder's z is y_w
    cylinder = (f'{_origin((0.0, 0.0, 0.0), spin_axis_along_z)}<geometry>'
                f'<cylinder radius="{radius!r}" length="{float(wheel_width)!r}"/></geometry>')
    steering, knuckle, spin, wheel = (names(side + name) for name in CORNER_NAMES)
    return [
        f'<joint name="{steering}" type="revolute">',
        f'  <parent link="{names.root}"/>',
        f'  <child link="{knuckle}"/>',
        f'  {_origin(ground_point)}',
        f'  <axis xyz="{_numbers(kingpin.kingpin_axis)}"/>',
        f'  <limit lower="{float(limits[0])!r}" upper="{float(limits[1])!r}" '
        f'effort="{STEERING_EFFORT!r}" velocity="{STEERING_VELOCITY!r}"/>',
        '</joint>',
        f'<link name="{knuckle}">',
        f'  {_inertial(knuckle_mass, centre, (0.0, 0.0, 0.0), knuckle_inertia)}',
        '</link>',
        f'<joint name="{spin}" type="continuous">',
        f'  <parent link="{knuckle}"/>',
        f'  <child link="{wheel}"/>',
        f'  {_origin(centre, mounting)}',
        '  <axis xyz="0.0 1.0 0.0"/>',
        '</joint>',
        f'<link name="{wheel}">',
        f'  <visual>{cylinder}</visual>',
        f'  <collision>{cylinder}</collision>',
        f'  {_inertial(wheel_mass, (0.0, 0.0, 0.0), spin_axis_along_z, wheel_inertia)}',
        '</link>',
    ]


def _rod(names, link, joint, start, end, radius):
    """Return the lines of a visual-only cylinder from start to end (m, in the root), fixed."""
    start, end = np.array(start, dtype=float), np.array(end, dtype=float)
    along = end - start
    length = float(np.linalg.norm(along))
    z = along / length
    x = np.cross((0.0, 0.0, 1.0), z) if abs(z[2]) < 0.9 else np.array((1.0, 0.0, 0.0))
    x = x - (x @ z) * z
    x /= np.linalg.norm(x)
    rotation = np.column_stack([x, np.cross(z, x), z])
    return [
        f'<joint name="{names(joint)}" type="fixed">',
        f'  <parent link="{names.root}"/>',
        f'  <child link="{names(link)}"/>',
        f'  {_origin(0.5 * (start + end), rpy_from_rotation(rotation))}',
        '</joint>',
        f'<link name="{names(link)}">',
        f'  <visual><geometry><cylinder radius="{radius!r}" length="{length!r}"/></geometry>'
        '</visual>',
        '</link>',
    ]


def steering_limits(axle):
    """
    Return ((low, high) of delta_L, (low, high) of delta_R), rad: the linkage's reach.

    The kingpin angles at the ends of axle.reach, the steering-wheel angles the linkage reaches:
    each delta_i is monotonic in theta on the branch through centre.
    """
    ends = [solve_axle(axle, float(theta)).steering_angles for theta in axle.reach]
    return tuple(tuple(sorted(float(end[index]) for end in ends)) for index in (0, 1))


def _document(body, comment, names, macro=None, default_prefix=''):
    """
    Return the URDF document of body's lines, or (macro: its name) the xacro macro of them.

    comment: lines written first as XML comments, each '--' (which a comment cannot hold) as
    '- -' and each ': ' as ' - ', so that the text passes ROS's ``-p robot_description:="$(cat
    ROBOT.urdf)"``, which parses the value as YAML (': ' would make it a mapping);
    default_prefix: the macro's default prefix.
    """
    lines = ['<?xml version="1.0" encoding="utf-8"?>']
    lines.extend(f'<!-- {line.replace("--", "- -").replace(": ", " - ")} -->'
                 for line in comment.splitlines())
    if macro is None:
        lines.append(f'<robot name="{names.root}">')
        lines.append(f'  <link name="{names.root}"/>')
        lines.extend('  ' + line for line in body)
    else:
        lines.append('<robot xmlns:xacro="http://www.ros.org/wiki/xacro">')
        lines.append(f'  <xacro:macro name="{macro}" '
                     f'params="parent prefix:=\'{default_prefix}\'">')
        lines.extend('    ' + line for line in body)
        lines.append('  </xacro:macro>')
    lines.append('</robot>')
    text = '\n'.join(lines) + '\n'
    if macro is None and text.count(f'<link name="{names.root}"') > 1:
        raise UrdfError(f'frame_id {names.root!r} is also the name of a link of the export: '
                        'choose another frame_id or a prefix')
    return text


def _export_names(prefix, frame_id, xacro):
    """Return the _Names of an export, the prefix and frame_id checked; raises UrdfError."""
    if not isinstance(prefix, str) or not PREFIX_PATTERN.fullmatch(prefix):
        raise UrdfError(f'the prefix must be letters, digits and underscores, got {prefix!r}')
    if xacro:
        return _Names('${prefix}', '${parent}')
    if not frame_id:
        raise UrdfError('frame_id is empty: the root link needs a name')
    return _Names(prefix, _attribute(frame_id))


def wheel_description(geometry, wheel_width, frame_id, prefix='', xacro=False, comment=''):
    """
    Return the URDF text (xacro: the xacro macro WHEEL_MACRO) of one steered wheel.

    geometry: its KingpinGeometry; wheel_width: the cylinder's length, m; frame_id: the root
    link, frame C (a xacro's joints hang from its parent argument instead, at C). Names are
    CORNER_NAMES after prefix (xacro: after its prefix argument, prefix its default). The
    steering limits are WHEEL_STEERING_LIMITS. Raises UrdfError for a prefix that is not
    letters, digits and underscores, or a frame_id that is empty or one of the export's links.
    """
    names = _export_names(prefix, frame_id, xacro)
    body = _corner(names, '', geometry, (0.0, 0.0, 0.0), WHEEL_STEERING_LIMITS, wheel_width)
    return _document(body, comment, names, WHEEL_MACRO if xacro else None, prefix)


def axle_description(axle, wheel_width, frame_id, prefix='', xacro=False, comment=''):
    """
    Return the URDF text (xacro: the xacro macro AXLE_MACRO) of a steered axle.

    axle: its axle.AxleGeometry; frame_id: the root link, frame A. Each wheel is
    wheel_description's, named with ``left_`` or ``right_`` after the prefix, its frame C at
    AxleSide.origin, its steering limits the kingpin angles over the linkage's reach
    (steering_limits). The rack linkage adds the rack and the tie rods, centred, as visual-only
    links on fixed joints (rack on rack_joint, left_tie_rod on left_tie_rod_joint, and the
    right's, after the prefix): robot_state_publisher does not move them.
    """
    names = _export_names(prefix, frame_id, xacro)
    body = []
    for side, limits in zip(axle.sides, steering_limits(axle)):
        body += _corner(names, f'{side.name}_', side.kingpin, side.origin, limits, wheel_width)
    if axle.linkage == 'rack':
        body += _rod(names, 'rack', 'rack_joint', axle.left.tie_rod_inner,
                     axle.right.tie_rod_inner, RACK_RADIUS)
        for side in axle.sides:
            body += _rod(names, f'{side.name}_tie_rod', f'{side.name}_tie_rod_joint',
                         side.tie_rod_inner, side.tie_rod_outer, TIE_ROD_RADIUS)
    return _document(body, comment, names, AXLE_MACRO if xacro else None, prefix)


def description_from_parameters(values, axle=False, prefix='', xacro=False, comment=''):
    """
    Return the URDF text (or xacro macro) of the wheel node's parameter values (axle: the axle's).

    values: as parameters.load_parameters_file gives them (every parameter of the node); the
    root is values['frame_id'], the cylinder's length values['wheel_width']. Raises UrdfError
    (a parameter that does not fit names it).
    """
    try:
        geometry = (axle_from_parameters if axle else geometry_from_parameters)(values)
    except ParameterError as error:
        raise UrdfError(str(error)) from None
    describe = axle_description if axle else wheel_description
    return describe(geometry, values['wheel_width'], values['frame_id'], prefix, xacro, comment)


# config/'s URDF and xacro files: {name: (what they are, the config/ params file of which)}.
CONFIG_DESCRIPTIONS = {
    'axle.urdf': ("The default car's steered front axle", 'axle.yaml'),
    'axle.urdf.xacro': ("The default car's steered front axle as a xacro macro", 'axle.yaml'),
    'front_left.urdf': ('The default front-left wheel', 'front_left.yaml'),
}


def config_descriptions():
    """
    Yield (file name, text) of config/'s URDF and xacro files (CONFIG_DESCRIPTIONS).

    Each is description_from_parameters of its config/ params file's values (parameters.
    CONFIG_FILES), as steer_tyre_urdf export of that file makes it (--xacro for a .xacro).
    """
    for file_name, (what, params_file) in CONFIG_DESCRIPTIONS.items():
        _, values, table = CONFIG_FILES[params_file]
        xacro = file_name.endswith('.xacro')
        command = f'steer_tyre_urdf export config/{params_file}{" (xacro)" if xacro else ""}'
        yield file_name, description_from_parameters(
            values, table is AXLE_TABLE, xacro=xacro,
            comment=f'{what}, {command}\nWritten by {CONFIG_COMMAND}')
