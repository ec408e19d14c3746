# Front-left wheel: the node's defaults.
# Written by: python -m steer_tyre_kinematics.parameters config
/**:
  ros__parameters:
    # Caster angle of the kingpin, about y_c; negative tilts its top rearwards (the paper's example: -5 deg) [rad], paper symbol phi
    caster_angle: -0.08726646259971647
    # Lean (inclination) angle of the kingpin, about x_c; positive tilts its top towards -y, inwards for a left wheel (the paper's example: 13 deg) [rad], paper symbol theta
    lean_angle: 0.22689280275926285
    # x_c of the point P where the kingpin axis meets the ground; positive is ahead of the wheel centre [m], paper symbol s_a
    kingpin_offset_x: 0.03
    # y_c of the point P where the kingpin axis meets the ground; negative is to the right, inboard of a left wheel [m], paper symbol s_b
    kingpin_offset_y: -0.02
    # Radius of the rigid wheel disc; the ground is the plane through its lowest point at delta = 0, z_c = -R_w for an upright wheel (-R_w cos(gamma0) with static camber) [m], paper symbol R_w
    wheel_radius: 0.3
    # Static camber gamma0: the camber of the wheel as mounted on the knuckle, at delta = 0; positive tilts its spin axis up, the top of the wheel towards -y (inwards for a left wheel, which vehicle engineers call negative camber); 0: upright. Camber outputs include it [rad]
    static_camber: 0.0
    # Static toe tau0: the road-wheel angle of the wheel as mounted on the knuckle, at delta = 0; positive heads it left, towards +y (toe-out for a left wheel); 0: straight ahead. Road-wheel angle outputs and inputs include it [rad]
    static_toe: 0.0
    # Vertical load of the ground on the tyre at T, used for kingpin_moment while no tyre_wrench is in force (4000 N: the front-left load of a 1,600 kg car with 51 % on the front axle) [N], paper symbol F_z
    vertical_load: 4000.0
    # Age on the node clock after which the last tyre_wrench no longer applies and the static vertical_load does again; 0: it never expires [s]
    tyre_wrench_timeout: 0.5
    # Highest rate of the RViz markers (visualization_msgs/msg/MarkerArray on markers), published with the latest state only while subscribed; 0: no markers [Hz]
    marker_rate: 10.0
    # Width of the wheel cylinder in the markers [m]
    wheel_width: 0.2
    # Period of the status of the steering input on /diagnostics; 0: no diagnostics [s]
    diagnostics_period: 1.0
    # Age on the node clock of the last valid steering input after which /diagnostics warns [s]
    input_timeout: 1.0
    # Header frame_id of the outputs: frame C, fixed to the car at the unsteered wheel centre
    frame_id: 'wheel_body'
    # TF frame of the wheel: when set, the node publishes on /tf (tf2_msgs/msg/TFMessage) per input the transforms from frame_id to it (the wheel pose) and from it to <tf_child_frame>_contact (the tyre contact frame); empty: no TF
    tf_child_frame: ''
    # JointState joint whose position is the steering angle delta [rad]; empty: subscribe to steering_angle (std_msgs/msg/Float64) instead
    steering_joint: ''
    # The vehicle's URDF (XML text, as robot_state_publisher takes it), read while urdf_steering_joint is set; empty: the latest on the robot_description topic (std_msgs/msg/String, transient local) instead
    robot_description: ''
    # URDF joint (revolute or continuous) the wheel steers about: when set, the geometry (caster_angle to wheel_radius, static camber and toe) and frame_id come from the URDF, set by the node, and the outputs are in frame B; empty: from the parameters
    urdf_steering_joint: ''
    # URDF link of the wheel, whose cylinder gives the wheel's centre, radius and spin axis; empty: the wheel link below urdf_steering_joint
    urdf_wheel_link: ''
    # URDF link of frame B, the frame of the outputs with a URDF geometry; empty: base_link if the URDF has it, else its root link
    urdf_base_frame: ''
    # What the steering input is: kingpin (delta [rad], the rotation about the kingpin axis) or road_wheel (psi [rad], the heading of the wheel in the ground plane, positive left; the node solves delta from it)
    input_angle: 'kingpin'
    # Reliability of the input subscription, reliable or best_effort; read-only
    input_qos: 'reliable'
    # Executor the node spins on: events (rclpy.experimental.EventsExecutor) or single_threaded (rclpy's SingleThreadedExecutor); read-only
    executor: 'events'
