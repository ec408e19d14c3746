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
URDFs the tests write, in the shapes real ones have, and the URDF's own forward kinematics.

car_urdf() writes a car's front axle from the paper's terms (kingpin angles and offsets, wheel
radius, static camber and toe per wheel) through the frames real URDFs use: a base_footprint
root, a rotated chassis link, prismatic suspension joints at rest, steering axes pointing down,
upside-down child frames (rpy pi about x), rpy of 1.5708, hinge links with decoy cylinders,
cylinders off their link's origin, xacro-style prefixed names. CASES names a set of them.

urdf_wheel_pose() is the forward kinematics of the URDF itself, from urdf_parser_py and numpy
alone (not steer_tyre_kinematics.urdf): the wheel's centre, spin axis, heading, lowest rim
point, camber and road-wheel angle at a joint position q. Other test modules import both.
"""

from dataclasses import dataclass
from dataclasses import field
from dataclasses import replace
import math

import numpy as np
from urdf_parser_py import urdf as urdf_model

# The URDF's rpy of a quarter turn as hand-written files have it (0.0008 rad off at 1.57).
QUARTER_TURN_AS_WRITTEN = 1.5708


@dataclass(frozen=True)
class Corner:
    """One steered front wheel of car_urdf(), the left one's numbers (the right is mirrored)."""

    caster_angle: float = math.radians(-5.0)
    lean_angle: float = math.radians(13.0)
    kingpin_offset_x: float = 0.03
    kingpin_offset_y: float = -0.02
    wheel_radius: float = 0.3
    static_camber: float = 0.0
    static_toe: float = 0.0
    wheel_width: float = 0.2
    centre: tuple = (1.2, 0.75, 0.3)
    """The wheel centre in B (base_link), m; the right wheel's is at -y."""
    axis_down: bool = False
    """The URDF axis points down: q = -delta."""
    joint_rpy: tuple = (0.0, 0.0, 0.0)
    """The steering joint frame's orientation in B (rpy), the axis written in it."""
    spin_joint: bool = True
    """A continuous spin joint from the hinge link to the wheel link; else the steering joint's
    child is the wheel link (ros2_control's carlikebot)."""
    wheel_rpy: tuple = (0.0, 0.0, 0.0)
    """The wheel link frame's orientation in B (rpy), the cylinder's origin written in it."""
    cylinder_offset: tuple = (0.0, 0.0, 0.0)
    """Where the cylinder centre lies from the wheel link's origin, m, in B."""
    decoy: bool = False
    """The hinge link has a small cylinder along y and a vertical one (a decoy)."""
    prismatic: bool = False
    """A prismatic suspension joint at rest between the chassis and the steering joint."""
    limits: tuple = (-0.6, 0.6)
    """(lower, upper) of q, rad; None: a continuous joint."""
    collision: bool = True
    """The wheel cylinder is a collision; else a visual (with a mesh collision)."""
    written_cylinder_rpy: tuple = None
    """The cylinder origin's rpy as a hand-written file has it (1.5708 0 0), its static
    camber and toe then what that gives; None: those of static_camber and static_toe."""


@dataclass(frozen=True)
class Car:
    """A car_urdf() description: its two front corners and the frames around them."""

    left: Corner = field(default_factory=Corner)
    right: Corner = None
    """None: the mirror image of left."""
    prefix: str = ''
    footprint: bool = False
    """A base_footprint root 0.3 m below base_link (dbw_mkz); else base_link is the root."""
    chassis_rpy: tuple = (0.0, 0.0, 0.0)
    """The chassis link (the steering joints' parent) relative to base_link."""
    chassis_xyz: tuple = (0.0, 0.0, 0.0)


def mirrored_corner(corner):
    """Return the right corner that mirrors a left one (y -> -y), its decorations kept."""
    x, y, z = corner.centre
    return replace(corner, lean_angle=-corner.lean_angle,
                   kingpin_offset_y=-corner.kingpin_offset_y,
                   static_camber=-corner.static_camber, static_toe=-corner.static_toe,
                   centre=(x, -y, z))


def right_corner(car):
    """Return car's right corner."""
    return car.right if car.right is not None else mirrored_corner(car.left)


def rpy_matrix(rpy):
    """Return Rz(yaw) Ry(pitch) Rx(roll) as a product of elementary rotations."""
    roll, pitch, yaw = rpy
    rx = np.array([[1, 0, 0], [0, math.cos(roll), -math.sin(roll)],
                   [0, math.sin(roll), math.cos(roll)]])
    ry = np.array([[math.cos(pitch), 0, math.sin(pitch)], [0, 1, 0],
                   [-math.sin(pitch), 0, math.cos(pitch)]])
    rz = np.array([[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0],
                   [0, 0, 1]])
    return rz @ ry @ rx


def matrix_rpy(rotation):
    """Return the rpy of a rotation matrix (the inverse of rpy_matrix away from pitch +-pi/2)."""
    return (math.atan2(rotation[2, 1], rotation[2, 2]),
            math.atan2(-rotation[2, 0], math.hypot(rotation[0, 0], rotation[1, 0])),
            math.atan2(rotation[1, 0], rotation[0, 0]))


def transform(rotation, translation):
    """Return the 4x4 homogeneous transform of a rotation and a translation."""
    result = np.eye(4)
    result[:3, :3], result[:3, 3] = rotation, translation
    return result


def spin_axis(camber, toe):
    """Return y_w at zero steer of a wheel of static camber and toe, rad (mount design)."""
    return np.array([-math.sin(toe) * math.cos(camber), math.cos(toe) * math.cos(camber),
                     math.sin(camber)])


def kingpin_unit_vector(caster, lean):
    """Return u of eq. (2): the direction (tan phi, -tan theta, 1), normalised."""
    vector = np.array([math.tan(caster), -math.tan(lean), 1.0])
    return vector / np.linalg.norm(vector)


def _origin(pose):
    """Return the <origin> element of a 4x4 transform."""
    xyz = ' '.join(repr(float(c)) for c in pose[:3, 3])
    rpy = ' '.join(repr(float(c)) for c in matrix_rpy(pose[:3, :3]))
    return f'<origin xyz="{xyz}" rpy="{rpy}"/>'


def _vector(values):
    return ' '.join(repr(float(c)) for c in values)


def _cylinder(kind, pose, radius, length):
    return (f'<{kind}>{_origin(pose)}<geometry><cylinder radius="{radius!r}" '
            f'length="{length!r}"/></geometry></{kind}>')


def corner_xml(name, corner, parent, parent_pose):
    """
    Return the links and joints of one corner, its steering joint below parent.

    name: the corner's name prefix (front_left_); parent_pose: the parent link's pose in B.
    The numbers are exact in B (the kingpin of caster_angle and lean_angle through P, the
    wheel disc of the static angles), whatever rotated frames carry them.
    """
    parts = []
    centre = np.array(corner.centre, dtype=float)
    spin = spin_axis(corner.static_camber, corner.static_toe)
    axis = kingpin_unit_vector(corner.caster_angle, corner.lean_angle)
    ground_point = centre + np.array([corner.kingpin_offset_x, corner.kingpin_offset_y,
                                      -corner.wheel_radius * math.cos(corner.static_camber)])
    # The joint's origin on the kingpin, above the wheel centre.
    joint_point = ground_point + 1.5 * corner.wheel_radius / axis[2] * axis
    if corner.prismatic:
        shock_pose = transform(np.eye(3), joint_point + np.array([0.0, 0.0, 0.1]))
        parts.append(f'<link name="{name}shock"/>')
        parts.append(f'<joint name="{name}shock_joint" type="prismatic">'
                     f'<parent link="{parent}"/><child link="{name}shock"/>'
                     f'{_origin(np.linalg.solve(parent_pose, shock_pose))}'
                     '<axis xyz="0 0 1"/><limit lower="-0.05" upper="0.05" effort="1000" '
                     'velocity="1"/></joint>')
        parent, parent_pose = f'{name}shock', shock_pose
    joint_pose = transform(rpy_matrix(corner.joint_rpy), joint_point)
    joint_axis = joint_pose[:3, :3].T @ (-axis if corner.axis_down else axis)
    hinge = f'{name}steering_hinge' if corner.spin_joint else f'{name}wheel'
    limit = ('' if corner.limits is None else
             f'<limit lower="{corner.limits[0]!r}" upper="{corner.limits[1]!r}" effort="10" '
             'velocity="1"/>')
    parts.append(f'<joint name="{name}steering_joint" '
                 f'type="{"continuous" if corner.limits is None else "revolute"}">'
                 f'<parent link="{parent}"/><child link="{hinge}"/>'
                 f'{_origin(np.linalg.solve(parent_pose, joint_pose))}'
                 f'<axis xyz="{_vector(joint_axis)}"/>{limit}</joint>')
    # Without a spin joint the wheel link is the steering joint's child: its frame is the joint's.
    wheel_pose = transform(rpy_matrix(corner.wheel_rpy),
                           centre - np.array(corner.cylinder_offset, dtype=float)) \
        if corner.spin_joint else joint_pose
    # The cylinder's z along the spin axis, pointing to the wheel's outside.
    outward = spin if corner.centre[1] > 0.0 else -spin
    heading = np.cross(spin, [0.0, 0.0, 1.0])
    heading /= np.linalg.norm(heading)
    cylinder_rotation = np.column_stack([heading, np.cross(outward, heading), outward])
    cylinder = np.linalg.solve(wheel_pose, transform(cylinder_rotation, centre))
    if corner.written_cylinder_rpy is not None:
        cylinder[:3, :3] = rpy_matrix(corner.written_cylinder_rpy)
    shape = 'collision' if corner.collision else 'visual'
    other = ('' if corner.collision else
             '<collision><geometry><mesh filename="package://car/wheel.dae"/></geometry>'
             '</collision>')
    wheel = (f'<link name="{name}wheel">'
             f'{_cylinder(shape, cylinder, corner.wheel_radius, corner.wheel_width)}'
             f'{other}</link>')
    if corner.spin_joint:
        decoys = ''
        if corner.decoy:
            decoys = (_cylinder('collision', transform(rpy_matrix((math.pi / 2, 0.0, 0.0)),
                                                       [0.0, 0.0, -0.05]), 0.02, 0.04)
                      + _cylinder('visual', np.eye(4), 0.03, 0.1))
        parts.append(f'<link name="{hinge}">{decoys}</link>')
        spin_in_wheel = wheel_pose[:3, :3].T @ spin
        parts.append(f'<joint name="{name}wheel_joint" type="continuous">'
                     f'<parent link="{hinge}"/><child link="{name}wheel"/>'
                     f'{_origin(np.linalg.solve(joint_pose, wheel_pose))}'
                     f'<axis xyz="{_vector(spin_in_wheel)}"/></joint>')
    parts.append(wheel)
    return '\n'.join(parts)


def car_urdf(car=Car()):
    """Return the URDF text of a car's front axle; its links and joints named by car.prefix."""
    p = car.prefix
    parts = ['<?xml version="1.0" encoding="utf-8"?>', f'<robot name="{p}car">',
             f'<link name="{p}base_link"><visual><geometry><box size="2 1 0.3"/></geometry>'
             '</visual></link>']
    base = f'{p}base_link'
    if car.footprint:
        parts.append(f'<link name="{p}base_footprint"/><joint name="{p}base_joint" '
                     f'type="fixed"><parent link="{p}base_footprint"/><child link="{base}"/>'
                     '<origin xyz="0 0 0.3" rpy="0 0 0"/></joint>')
    chassis_pose = transform(rpy_matrix(car.chassis_rpy), car.chassis_xyz)
    parts.append(f'<link name="{p}chassis"/><joint name="{p}chassis_joint" type="fixed">'
                 f'<parent link="{base}"/><child link="{p}chassis"/>{_origin(chassis_pose)}'
                 '</joint>')
    # A centre-line wheel on the chassis, as ros2_control's carlikebot has: not below a joint.
    parts.append(f'<link name="{p}virtual_front_wheel">'
                 + _cylinder('visual', transform(rpy_matrix((math.pi / 2, 0, 0)), [1, 0, 0]),
                             0.3, 0.1) + '</link>'
                 f'<joint name="{p}virtual_front_wheel_joint" type="revolute">'
                 f'<parent link="{base}"/><child link="{p}virtual_front_wheel"/>'
                 '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>'
                 '</joint>')
    for side, corner in (('left', car.left), ('right', right_corner(car))):
        parts.append(corner_xml(f'{p}front_{side}_', corner, f'{p}chassis', chassis_pose))
    parts.append('</robot>')
    return '\n'.join(parts) + '\n'


def steering_joint(car, side):
    """Return the name of one side's steering joint in car_urdf(car)."""
    return f'{car.prefix}front_{side}_steering_joint'


def wheel_link(car, side):
    """Return the name of one side's wheel link in car_urdf(car)."""
    return f'{car.prefix}front_{side}_wheel'


def base_link(car):
    """Return the name of car_urdf(car)'s base_link."""
    return f'{car.prefix}base_link'


# Cars in the shapes of real URDFs, with tilted kingpins up to 15 deg, static camber up to 2 deg
# and toe up to 1 deg.
_STEEP = Corner(caster_angle=math.radians(-15.0), lean_angle=math.radians(15.0),
                kingpin_offset_x=0.05, kingpin_offset_y=-0.06)
_QUARTER = (QUARTER_TURN_AS_WRITTEN, 0.0, 0.0)
CASES = {
    'paper': Car(),
    'upright_no_camber': Car(Corner(caster_angle=0.0, lean_angle=0.0, kingpin_offset_x=0.0,
                                    kingpin_offset_y=0.0)),
    'cambered_toed': Car(Corner(static_camber=math.radians(-2.0), static_toe=math.radians(1.0))),
    'steep_cambered': Car(replace(_STEEP, static_camber=math.radians(2.0),
                                  static_toe=math.radians(-1.0))),
    'axis_down_upside_down': Car(
        Corner(axis_down=True, joint_rpy=(math.pi, 0.0, 0.0), wheel_rpy=_QUARTER,
               static_camber=math.radians(1.0)),
        replace(mirrored_corner(Corner(static_camber=math.radians(1.0))),
                joint_rpy=(-1.57, 0.0, 0.3), axis_down=True, limits=None)),
    'hinge_decoys_offset_cylinders': Car(
        Corner(decoy=True, joint_rpy=(math.pi, 0.0, 0.0), cylinder_offset=(0.0, 0.02185, 0.0),
               wheel_rpy=(0.2, -0.1, 0.4), static_toe=math.radians(-1.0)),
        prefix='robot1_', chassis_rpy=(0.0, 0.0, math.pi / 2), chassis_xyz=(0.8, 0.0, 0.5)),
    'footprint_prismatic_visual': Car(
        Corner(prismatic=True, collision=False, spin_joint=False, joint_rpy=(0, 0, 1.5707963),
               lean_angle=math.radians(8.0), static_camber=math.radians(-1.5)),
        footprint=True, chassis_rpy=(0.01, -0.02, 0.03), chassis_xyz=(0.1, 0.0, -0.2)),
    'as_written': Car(Corner(caster_angle=0.0, lean_angle=0.0, kingpin_offset_x=0.0,
                             kingpin_offset_y=0.01, written_cylinder_rpy=_QUARTER)),
}


def _joint_motion(joint, position):
    """Return the 4x4 motion of a joint at position (rad or m): Rodrigues or a slide."""
    if joint.type in ('fixed', 'floating', 'planar') or position == 0.0:
        return np.eye(4)
    axis = np.array(joint.axis if joint.axis is not None else (1.0, 0.0, 0.0), dtype=float)
    axis /= np.linalg.norm(axis)
    if joint.type == 'prismatic':
        return transform(np.eye(3), position * axis)
    skew = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    rotation = (np.eye(3) + math.sin(position) * skew
                + (1.0 - math.cos(position)) * skew @ skew)
    return transform(rotation, np.zeros(3))


def _joint_origin(joint):
    if joint.origin is None:
        return np.eye(4)
    xyz = joint.origin.xyz if joint.origin.xyz is not None else (0.0, 0.0, 0.0)
    rpy = joint.origin.rpy if joint.origin.rpy is not None else (0.0, 0.0, 0.0)
    return transform(rpy_matrix(rpy), xyz)


def link_pose(robot, link, positions=None):
    """Return the 4x4 pose of link in the URDF's root, joints at positions ({name: q}) or 0."""
    positions = positions or {}
    pose = np.eye(4)
    for name in robot.get_chain(robot.get_root(), link, links=False):
        joint = robot.joint_map[name]
        pose = pose @ _joint_origin(joint) @ _joint_motion(joint, positions.get(name, 0.0))
    return pose


def wheel_cylinder(robot, link):
    """Return (origin 4x4 in the link, radius, length) of the link's largest cylinder."""
    elements = robot.link_map[link].collisions + robot.link_map[link].visuals
    cylinders = [element for element in robot.link_map[link].collisions
                 if isinstance(element.geometry, urdf_model.Cylinder)] or [
        element for element in elements if isinstance(element.geometry, urdf_model.Cylinder)]
    widest = max(cylinders, key=lambda element: element.geometry.radius)
    return _joint_origin(widest), widest.geometry.radius, widest.geometry.length


@dataclass(frozen=True)
class WheelPose:
    """The URDF's own kinematics of a wheel at one joint position, every vector in B."""

    centre: np.ndarray
    rotation: np.ndarray
    """Columns x_w (heading, horizontal at zero steer), y_w (spin axis, left), z_w."""
    contact_point: np.ndarray
    """The lowest point of the wheel disc's rim."""
    original_contact_point: np.ndarray
    """The rim point that was lowest at zero steer, carried with the wheel."""
    camber: float
    road_wheel_angle: float
    contact_drift: float
    jacking_height: float
    kingpin_axis: np.ndarray
    """u, pointing up."""
    ground_point: np.ndarray
    """Where the kingpin meets the ground plane of the zero-steer contact point."""


def lowest_rim_point(centre, spin, radius):
    """Return the lowest point of a disc of centre, unit spin axis and radius."""
    down = np.array([0.0, 0.0, -1.0])
    in_plane = down - (down @ spin) * spin
    return centre + radius * in_plane / np.linalg.norm(in_plane)


def urdf_wheel_pose(robot, joint_name, wheel, base, q):
    """Return the WheelPose of a wheel link at steering joint position q (rad), in base."""
    base_pose = link_pose(robot, base)
    origin, radius, _ = wheel_cylinder(robot, wheel)

    def cylinder_in_base(position):
        return np.linalg.inv(base_pose) @ link_pose(robot, wheel, {joint_name: position}) @ origin

    rest, moved = cylinder_in_base(0.0), cylinder_in_base(q)
    turn = moved[:3, :3] @ rest[:3, :3].T
    spin0 = rest[:3, 2] * math.copysign(1.0, rest[1, 2])
    heading0 = np.cross(spin0, [0.0, 0.0, 1.0])
    heading0 /= np.linalg.norm(heading0)
    x_w, y_w = turn @ heading0, turn @ spin0
    rotation = np.column_stack([x_w, y_w, np.cross(x_w, y_w)])
    centre = moved[:3, 3]
    contact = lowest_rim_point(centre, y_w, radius)
    contact0 = lowest_rim_point(rest[:3, 3], spin0, radius)
    original = centre + turn @ (contact0 - rest[:3, 3])
    lever = (contact - centre) / radius
    joint = robot.joint_map[joint_name]
    parent_pose = (np.linalg.inv(base_pose) @ link_pose(robot, joint.parent)
                   @ _joint_origin(joint))
    axis = parent_pose[:3, :3] @ np.array(joint.axis, dtype=float)
    axis = axis / np.linalg.norm(axis) * math.copysign(1.0, axis[2])
    along = (contact0[2] - parent_pose[2, 3]) / axis[2]
    return WheelPose(
        centre, rotation, contact, original, math.asin(y_w[2]), math.atan2(x_w[1], x_w[0]),
        math.atan2(lever @ rotation[:, 0], -(lever @ rotation[:, 2])), contact0[2] - contact[2],
        axis, parent_pose[:3, 3] + along * axis)


def quaternion(rotation):
    """Return (x, y, z, w), w >= 0, of a rotation of less than a half turn (w from the trace)."""
    w = math.sqrt(1.0 + np.trace(rotation)) / 2.0
    return np.array([(rotation[2, 1] - rotation[1, 2]) / (4.0 * w),
                     (rotation[0, 2] - rotation[2, 0]) / (4.0 * w),
                     (rotation[1, 0] - rotation[0, 1]) / (4.0 * w), w])


def parse(text):
    """Return urdf_parser_py's Robot of a URDF text, its warnings dropped."""
    from urdf_parser_py.xml_reflection import core
    hook, core.on_error = core.on_error, lambda message: None
    try:
        return urdf_model.URDF.from_xml_string(text.encode('utf-8'))
    finally:
        core.on_error = hook
