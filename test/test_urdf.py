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

"""urdf.py: the geometry a URDF gives against the URDF's own kinematics, and bad input."""

from dataclasses import replace
import math
import random

import numpy as np
import pytest
from steer_tyre_kinematics.axle import solve_axle
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.kinematics import solve_float
from steer_tyre_kinematics.urdf import axle_from_urdf
from steer_tyre_kinematics.urdf import axle_geometry
from steer_tyre_kinematics.urdf import MAX_DESCRIPTION_BYTES
from steer_tyre_kinematics.urdf import UrdfError
from steer_tyre_kinematics.urdf import wheel_from_urdf
from steer_tyre_kinematics.urdf import WHEEL_PARAMETERS
from urdf_cases import base_link
from urdf_cases import Car
from urdf_cases import car_urdf
from urdf_cases import CASES
from urdf_cases import Corner
from urdf_cases import parse
from urdf_cases import quaternion
from urdf_cases import right_corner
from urdf_cases import steering_joint
from urdf_cases import urdf_wheel_pose
from urdf_cases import wheel_link

SIDES = ('left', 'right')
# Joint positions tried, rad: within every case's limits.
POSITIONS = (-0.55, -0.3, -0.05, 0.0, 0.1, 0.35, 0.6)


def corner_of(car, side):
    """Return the Corner that car_urdf wrote for one side."""
    return car.left if side == 'left' else right_corner(car)


@pytest.mark.parametrize('side', SIDES)
@pytest.mark.parametrize('case', [name for name, car in CASES.items()
                                  if car.left.written_cylinder_rpy is None])
def test_parameters_are_those_the_urdf_was_written_from(case, side):
    car = CASES[case]
    corner = corner_of(car, side)
    wheel = wheel_from_urdf(car_urdf(car), steering_joint(car, side))
    assert wheel.base_frame == base_link(car)
    assert wheel.wheel_link == wheel_link(car, side)
    assert set(wheel.parameters) == set(WHEEL_PARAMETERS)
    for name, value in wheel.parameters.items():
        assert value == pytest.approx(getattr(corner, name), abs=1e-12), name
    assert wheel.origin == pytest.approx(corner.centre, abs=1e-12)
    assert wheel.wheel_width == corner.wheel_width
    assert wheel.joint_sign == (-1.0 if corner.axis_down else 1.0)
    limits = (-math.inf, math.inf) if corner.limits is None else corner.limits
    assert wheel.joint_limits == limits
    assert wheel.steering_limits == tuple(sorted(wheel.joint_sign * q for q in limits))
    for name, value in wheel.parameters.items():
        if hasattr(wheel.geometry, name):
            assert getattr(wheel.geometry, name) == value


def assert_pose_matches(wheel, pose, state, tolerance):
    """Assert that a core state (in C) plus wheel.origin is the URDF's pose (in B)."""
    origin = np.array(wheel.origin)
    np.testing.assert_allclose(np.array(state.wheel_center) + origin, pose.centre, rtol=0,
                               atol=tolerance)
    np.testing.assert_allclose(np.array(state.rotation), pose.rotation, rtol=0, atol=tolerance)
    np.testing.assert_allclose(np.array(state.quaternion), quaternion(pose.rotation), rtol=0,
                               atol=tolerance)
    np.testing.assert_allclose(np.array(state.contact_point) + origin, pose.contact_point,
                               rtol=0, atol=tolerance)
    np.testing.assert_allclose(np.array(state.original_contact_point) + origin,
                               pose.original_contact_point, rtol=0, atol=tolerance)
    for name in ('camber', 'road_wheel_angle', 'contact_drift', 'jacking_height'):
        assert getattr(state, name) == pytest.approx(getattr(pose, name), abs=tolerance), name


@pytest.mark.parametrize('side', SIDES)
@pytest.mark.parametrize('case', CASES)
def test_core_poses_are_the_urdf_kinematics(case, side):
    car = CASES[case]
    text = car_urdf(car)
    robot = parse(text)
    wheel = wheel_from_urdf(text, steering_joint(car, side))
    for q in POSITIONS:
        pose = urdf_wheel_pose(robot, steering_joint(car, side), wheel.wheel_link,
                               wheel.base_frame, q)
        assert_pose_matches(wheel, pose, solve_float(wheel.geometry, wheel.joint_sign * q),
                            1e-12)
        np.testing.assert_allclose(wheel.geometry.kingpin_axis, pose.kingpin_axis, rtol=0,
                                   atol=1e-12)
        np.testing.assert_allclose(np.array(wheel.geometry.ground_point) + wheel.origin,
                                   pose.ground_point, rtol=0, atol=1e-12)
    states = solve(wheel.geometry, wheel.joint_sign * np.array(POSITIONS))
    assert np.array_equal(states.wheel_center[3], solve_float(wheel.geometry, 0.0).wheel_center)


def test_the_wheel_is_the_largest_cylinder_below_the_joint_not_a_decoy():
    car = CASES['hinge_decoys_offset_cylinders']
    text = car_urdf(car)
    assert wheel_from_urdf(text, steering_joint(car, 'left')).wheel_link == \
        wheel_link(car, 'left')
    hinge = f'{car.prefix}front_left_steering_hinge'
    # Named, the hinge's small decoy along y is taken: a horizontal cylinder below the joint.
    decoy = wheel_from_urdf(text, steering_joint(car, 'left'), hinge)
    assert decoy.parameters['wheel_radius'] == 0.02
    # Without it, the hinge's vertical visual cylinder is no wheel.
    start = text.index(f'<link name="{hinge}">') + len(f'<link name="{hinge}">')
    vertical = text[:start] + text[text.index('</collision>', start) + len('</collision>'):]
    with pytest.raises(UrdfError, match=f"wheel link '{hinge}': its cylinder axis "
                                        r'\(.*\) in B is more than 45 deg'):
        wheel_from_urdf(vertical, steering_joint(car, 'left'), hinge)
    assert wheel_from_urdf(vertical, steering_joint(car, 'left')).wheel_link == \
        wheel_link(car, 'left')


def test_two_largest_cylinders_are_an_ambiguity_naming_both():
    car = CASES['hinge_decoys_offset_cylinders']
    text = car_urdf(car).replace('radius="0.02"', 'radius="0.3"')
    with pytest.raises(UrdfError, match='links .*steering_hinge.* and .*wheel.* both have the '
                                        'largest'):
        wheel_from_urdf(text, steering_joint(car, 'left'))


def test_a_visual_cylinder_serves_where_the_collision_is_a_mesh():
    car = CASES['footprint_prismatic_visual']
    wheel = wheel_from_urdf(car_urdf(car), steering_joint(car, 'left'))
    assert wheel.parameters['wheel_radius'] == car.left.wheel_radius
    assert wheel.base_frame == 'base_link'   # base_footprint is the root


def test_base_frame_can_be_any_link():
    car = CASES['footprint_prismatic_visual']
    text = car_urdf(car)
    in_base = wheel_from_urdf(text, steering_joint(car, 'left'))
    in_footprint = wheel_from_urdf(text, steering_joint(car, 'left'),
                                   base_frame='base_footprint')
    assert in_footprint.origin == pytest.approx(np.add(in_base.origin, (0, 0, 0.3)), abs=1e-15)
    assert in_footprint.parameters == pytest.approx(in_base.parameters, abs=1e-15)
    root = car_urdf(Car())
    assert wheel_from_urdf(root.replace('"base_link"', '"body"'),
                           steering_joint(Car(), 'left')).base_frame == 'body'


@pytest.mark.parametrize('case', CASES)
def test_axle_left_is_the_wheel_on_plus_y_whatever_the_names(case):
    car = CASES[case]
    text = car_urdf(car)
    axle = axle_from_urdf(text, steering_joint(car, 'right'), steering_joint(car, 'left'))
    left, right = (wheel_from_urdf(text, steering_joint(car, side)) for side in SIDES)
    assert (axle.left, axle.right) == (left, right)
    assert axle.track == left.origin[1] - right.origin[1]
    assert axle.origin == tuple(0.5 * (a + b) for a, b in zip(left.origin, right.origin))
    assert axle.parameters['track'] == axle.track
    assert axle.parameters['wheel_radius'] == left.parameters['wheel_radius']
    for side, wheel in (('left', left), ('right', right)):
        for name in ('caster_angle', 'lean_angle', 'kingpin_offset_x', 'kingpin_offset_y',
                     'static_camber', 'static_toe'):
            assert axle.parameters[f'{side}.{name}'] == wheel.parameters[name]


@pytest.mark.parametrize('linkage', ['ackermann', 'rack'])
@pytest.mark.parametrize('case', CASES)
def test_axle_geometry_places_each_wheel_as_the_urdf_does(case, linkage):
    car = CASES[case]
    text = car_urdf(car)
    robot = parse(text)
    axle = axle_from_urdf(text, steering_joint(car, 'left'), steering_joint(car, 'right'))
    geometry = axle_geometry(axle, {'linkage': linkage, 'wheelbase': 2.7})
    for side, wheel in zip(geometry.sides, (axle.left, axle.right)):
        assert side.origin == tuple(c - a for c, a in zip(wheel.origin, axle.origin))
    # The wheel in A plus A's origin is the wheel in B (its steering angle from the linkage).
    placed = axle._replace(left=axle.left._replace(origin=axle.origin),
                           right=axle.right._replace(origin=axle.origin))
    for theta in (-4.0, -1.0, 0.0, 2.5):
        state = solve_axle(geometry, theta)
        for delta, wheel, wheel_in_a, name in zip(state.steering_angles, (axle.left, axle.right),
                                                  state.wheels, ('left', 'right')):
            pose = urdf_wheel_pose(robot, wheel.steering_joint, wheel.wheel_link,
                                   axle.base_frame, wheel.joint_sign * delta)
            assert_pose_matches(getattr(placed, name), pose, wheel_in_a, 1e-12)


def test_axle_geometry_that_does_not_fit_names_the_parameter():
    car = Car()
    axle = axle_from_urdf(car_urdf(car), steering_joint(car, 'left'), steering_joint(car, 'right'))
    with pytest.raises(UrdfError, match='wheelbase must be'):
        axle_geometry(axle, {'wheelbase': -1.0})


def test_axle_refusals():
    car = Car()
    text = car_urdf(car)
    left, right = steering_joint(car, 'left'), steering_joint(car, 'right')
    with pytest.raises(UrdfError, match='given for both wheels'):
        axle_from_urdf(text, left, left)
    one_side = car_urdf(Car(right=replace(Corner(), centre=(1.2, 0.1, 0.3))))
    with pytest.raises(UrdfError, match='one wheel on each side'):
        axle_from_urdf(one_side, left, right)
    radii = car_urdf(Car(right=replace(right_corner(car), wheel_radius=0.31)))
    with pytest.raises(UrdfError, match='radii 0.3 and 0.31 m'):
        axle_from_urdf(radii, left, right)


def _joint_block(text, name):
    """Return the <joint ...> element of name in a car_urdf text."""
    start = text.index(f'<joint name="{name}"')
    return text[start:text.index('</joint>', start) + len('</joint>')]


def _bad_inputs():
    """Yield (name, description, joint, wheel link, what the message must say)."""
    car = Car()
    text = car_urdf(car)
    joint = steering_joint(car, 'left')
    block = _joint_block(text, joint)
    yield 'malformed XML', text[:-20], joint, None, 'not well-formed XML'
    yield 'not a robot', '<robot><link/></robot>', joint, None, 'not a URDF'
    yield 'empty', ' \n', joint, None, 'empty'
    yield 'over 10 MB', text.replace('<robot name="car">', '<robot name="car"><!--'
                                     + 'x' * MAX_DESCRIPTION_BYTES + '-->'), joint, None, \
        'more than the 10485760'
    yield 'not UTF-8 bytes', text.encode('utf-8').replace(b'name="car"', b'name="\xff"'), joint, \
        None, 'not UTF-8'
    yield 'not UTF-8 text', text.replace('name="car"', 'name="\udcff"'), joint, None, \
        'not UTF-8'
    yield 'missing joint', text, 'front_steering', None, "'front_steering' is not a joint"
    yield 'missing link', text, joint, 'wheel', "wheel link 'wheel' is not a link"
    yield 'missing base frame', text, joint, None, "base frame 'odom' is not a link"
    yield 'joint to a missing link', text.replace('<child link="front_left_wheel"/>',
                                                  '<child link="front_left_tyre"/>'), joint, \
        None, "its child link 'front_left_tyre' is not in the URDF"
    yield 'fixed steering joint', text.replace(block, block.replace('type="revolute"',
                                                                    'type="fixed"')), joint, \
        None, f"steering joint '{joint}' is fixed"
    yield 'prismatic steering joint', text.replace(block, block.replace(
        'type="revolute"', 'type="prismatic"')), joint, None, 'is prismatic'
    yield 'wheel without a cylinder', text.replace('<cylinder', '<sphere'), joint, None, \
        'no link below it has a cylinder'
    yield 'named wheel without a cylinder', text, joint, 'front_left_steering_hinge', \
        'has no cylinder'
    axis = block[block.index('<axis'):block.index('/>', block.index('<axis')) + 2]
    yield 'axis of zero length', text.replace(axis, '<axis xyz="0 0 0"/>'), joint, None, \
        'its axis has zero length'
    yield 'horizontal axis', text.replace(block, block.replace(axis, '<axis xyz="1 0 0"/>')
                                          .replace(block[block.index('<origin'):block.index(
                                              '/>', block.index('<origin')) + 2],
                                              '<origin xyz="1 1 1" rpy="0 0 0"/>')), joint, \
        None, 'its axis is horizontal'
    origin = block[block.index('<origin'):block.index('/>', block.index('<origin')) + 2]
    yield 'missing axis', text.replace(block, block.replace(axis, '').replace(
        origin, '<origin xyz="1 1 1" rpy="0 0 0"/>')), joint, None, \
        'its axis is horizontal in B (it has no <axis>: the URDF default, 1 0 0)'
    yield 'NaN in an origin', text.replace(origin, '<origin xyz="nan 0 0" rpy="0 0 0"/>'), \
        joint, None, f"joint '{joint}': origin xyz is not finite"
    wheel = text.index('<link name="front_left_wheel">')
    yield 'NaN in a cylinder', text[:wheel] + text[wheel:].replace(
        'radius="0.3"', 'radius="nan"', 1), joint, None, \
        "link 'front_left_wheel': its cylinder radius must be a finite number"
    yield 'a loop', text.replace('<parent link="base_link"/><child link="chassis"/>',
                                 '<parent link="front_left_wheel"/><child link="chassis"/>'), \
        joint, None, 'not below the root'
    yield 'two roots', text.replace('</robot>', '<link name="odom"/></robot>'), joint, None, \
        'the URDF has 2 roots'
    yield 'a link with two parents', text.replace('</robot>', '<joint name="extra" type="fixed">'
                                                  '<parent link="base_link"/><child link="'
                                                  'chassis"/></joint></robot>'), joint, None, \
        "link 'chassis' is the child of two joints"
    yield 'revolute without limits', text.replace(block, block[:block.index('<limit')]
                                                  + '</joint>'), joint, None, 'without <limit>'
    yield 'a wheel that does not turn with the joint', text, joint, 'virtual_front_wheel', \
        'does not turn with steering joint'


BAD_INPUTS = list(_bad_inputs())


@pytest.mark.parametrize('name, description, joint, link, message', BAD_INPUTS,
                         ids=[case[0] for case in BAD_INPUTS])
def test_bad_input_is_one_line_naming_it(capfd, name, description, joint, link, message):
    base = 'odom' if name == 'missing base frame' else None
    with pytest.raises(UrdfError) as raised:
        wheel_from_urdf(description, joint, link, base)
    text = str(raised.value)
    assert message in text
    assert '\n' not in text and len(text) < 400
    assert isinstance(raised.value, ValueError)
    assert capfd.readouterr() == ('', '')


def test_transmissions_and_gazebo_elements_are_neither_read_nor_printed(capfd):
    car = Car()
    # A pre-Indigo transmission (hardwareInterface only under actuator), which urdf_parser_py
    # rejects, and a gazebo element it warns about.
    text = car_urdf(car).replace('</robot>', '<gazebo reference="chassis"><x/></gazebo>'
                                 '<transmission name="t"><type>a</type><joint name="j"/>'
                                 '<actuator name="m"><hardwareInterface>E</hardwareInterface>'
                                 '</actuator></transmission></robot>')
    assert wheel_from_urdf(text, steering_joint(car, 'left')) == \
        wheel_from_urdf(car_urdf(car), steering_joint(car, 'left'))
    assert capfd.readouterr() == ('', '')


def test_mangled_descriptions_give_a_wheel_or_one_line(capfd):
    """Random cuts and splices of the cars' URDFs: never an exception other than UrdfError."""
    rng = random.Random(30)
    texts = [car_urdf(car) for car in CASES.values()]
    splices = ('nan', 'inf', '1e400', '', '"', '<', '>', '&x;', '0 0', '1 2 3 4', 'fixed',
               'floating', 'planar', '-0', '1e-320')
    refused = 0
    for _ in range(400):
        text = rng.choice(texts)
        for _ in range(rng.randint(1, 3)):
            at = rng.randrange(len(text))
            text = text[:at] + rng.choice(splices) + text[at + rng.randint(0, 8):]
        try:
            axle_from_urdf(text, 'front_left_steering_joint', 'front_right_steering_joint')
        except UrdfError as error:
            refused += 1
            assert '\n' not in str(error)
    assert refused > 300
    assert capfd.readouterr() == ('', '')
