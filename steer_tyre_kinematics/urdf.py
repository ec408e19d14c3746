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
wheels in A where the URDF has them.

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
import threading
from typing import NamedTuple

from lxml import etree
import numpy as np
from urdf_parser_py import urdf as urdf_model
from urdf_parser_py.xml_reflection import core as xml_reflection

from .parameters import axle_from_parameters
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
    return UrdfWheel(base_frame, steering_joint, link, sign, limits, steering_limits,
                     tuple(float(c) for c in centre), float(length), parameters, geometry)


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
