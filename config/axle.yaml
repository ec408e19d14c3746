# Steered front axle: the axle's defaults, a passenger car with the rack behind the axle.
# Written by: python -m steer_tyre_kinematics.parameters config
/**:
  ros__parameters:
    # Track of the axle: the distance between its two unsteered wheel centres, which lie at y_A = +-track/2 [m]
    track: 1.6
    # Wheelbase: the distance from this axle back to the rear axle, on whose line ideal Ackermann steering places the turn centre [m]
    wheelbase: 2.7
    # Radius of both rigid wheel discs; the ground under each is the plane through its lowest point at zero steer, z_A = -R_w for upright wheels [m], paper symbol R_w
    wheel_radius: 0.3
    # How the steering-wheel angle steers the wheels: rack (a rack and two tie rods, from the hardpoints) or ackermann (bicycle angle = steering-wheel angle / steering_ratio, then an Ackermann map of ackermann_percentage)
    linkage: 'rack'
    # Rack travel per radian of steering-wheel angle (rack linkage); 0.008: 50 mm per turn [m/rad]
    rack_gain: 0.008
    # Steering-wheel angle per bicycle angle (ackermann linkage)
    steering_ratio: 15.0
    # Ackermann map of the ackermann linkage: 100 ideal Ackermann, 0 parallel steer, negative anti-Ackermann [%]
    ackermann_percentage: 100.0
    # What the steering input is: steering_wheel (theta [rad], the steering-wheel angle, positive left, on steering_wheel_angle), bicycle (psi_b [rad], the bicycle angle, on bicycle_angle_cmd; the node solves theta from it) or ackermann (psi_b as drive.steering_angle of ackermann_msgs/msg/AckermannDriveStamped on ackermann_cmd, the outputs stamped with its header stamp when non-zero)
    input: 'steering_wheel'
    # JointState joint whose position is the steering input [rad]: theta for input steering_wheel, else psi_b; empty: subscribe to the topic of input instead
    steering_joint: ''
    # Header frame_id of the outputs: frame A, fixed to the car midway between the two unsteered wheel centres
    frame_id: 'front_axle'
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
    # Reliability of the input subscription, reliable or best_effort; read-only
    input_qos: 'reliable'
    # Executor the node spins on: events (rclpy.experimental.EventsExecutor) or single_threaded (rclpy's SingleThreadedExecutor); read-only
    executor: 'events'
    # The vehicle's URDF (XML text, as robot_state_publisher takes it), read while left.urdf_steering_joint and right.urdf_steering_joint are set; empty: the latest on the robot_description topic (std_msgs/msg/String, transient local) instead
    robot_description: ''
    # URDF link of frame B, the frame of the outputs with a URDF geometry; empty: base_link if the URDF has it, else its root link
    urdf_base_frame: ''
    left:
      # Left wheel: TF child frame: when set, the TFMessage that the node publishes on /tf per input holds the transforms from frame_id to it (this wheel's pose in A) and from it to its name with the suffix _contact (its tyre contact frame); empty: none of this wheel's
      tf_child_frame: ''
      # Left wheel: URDF joint (revolute or continuous) this wheel steers about: with both wheels' set, the axle's geometry (track, wheel_radius, each wheel's kingpin, static camber and toe) and frame_id come from the URDF, set by the node, and the outputs are in frame B; both empty: from the parameters
      urdf_steering_joint: ''
      # Left wheel: URDF link of the wheel, whose cylinder gives the wheel's centre, radius and spin axis; empty: the wheel link below this wheel's urdf_steering_joint
      urdf_wheel_link: ''
      # Left wheel: caster angle of the kingpin, about y_c; negative tilts its top rearwards (the paper's example: -5 deg) [rad], paper symbol phi
      caster_angle: -0.08726646259971647
      # Left wheel: lean (inclination) angle of the kingpin, about x_c; positive tilts its top towards -y, inwards for a left wheel (the paper's example: 13 deg) [rad], paper symbol theta
      lean_angle: 0.22689280275926285
      # Left wheel: x_c of the point P where the kingpin axis meets the ground; positive is ahead of the wheel centre [m], paper symbol s_a
      kingpin_offset_x: 0.03
      # Left wheel: y_c of the point P where the kingpin axis meets the ground; negative is to the right, inboard of a left wheel [m], paper symbol s_b
      kingpin_offset_y: -0.02
      # Left wheel: static camber gamma0: the camber of the wheel as mounted on the knuckle, at delta = 0; positive tilts its spin axis up, the top of the wheel towards -y (inwards for a left wheel, which vehicle engineers call negative camber); 0: upright. Camber outputs include it [rad]
      static_camber: 0.0
      # Left wheel: static toe tau0: the road-wheel angle of the wheel as mounted on the knuckle, at delta = 0; positive heads it left, towards +y (toe-out for a left wheel); 0: straight ahead. Road-wheel angle outputs and inputs include it [rad]
      static_toe: 0.0
      # Left wheel: vertical load of the ground on the tyre at T, used for kingpin_moment while no tyre_wrench is in force (4000 N: the front-left load of a 1,600 kg car with 51 % on the front axle) [N], paper symbol F_z
      vertical_load: 4000.0
      # Left wheel: rack-end ball joint of the tie rod, (x, y, z) in the axle frame A with the rack centred (rack linkage) [m]
      tie_rod_inner: [-0.14, 0.38, -0.05]
      # Left wheel: steering-arm ball joint of the tie rod, (x, y, z) in A at delta = 0; it turns with the knuckle about the kingpin (rack linkage) [m]
      tie_rod_outer: [-0.14, 0.68, -0.05]
    right:
      # Right wheel: TF child frame: when set, the TFMessage that the node publishes on /tf per input holds the transforms from frame_id to it (this wheel's pose in A) and from it to its name with the suffix _contact (its tyre contact frame); empty: none of this wheel's
      tf_child_frame: ''
      # Right wheel: URDF joint (revolute or continuous) this wheel steers about: with both wheels' set, the axle's geometry (track, wheel_radius, each wheel's kingpin, static camber and toe) and frame_id come from the URDF, set by the node, and the outputs are in frame B; both empty: from the parameters
      urdf_steering_joint: ''
      # Right wheel: URDF link of the wheel, whose cylinder gives the wheel's centre, radius and spin axis; empty: the wheel link below this wheel's urdf_steering_joint
      urdf_wheel_link: ''
      # Right wheel: caster angle of the kingpin, about y_c; negative tilts its top rearwards (the paper's example: -5 deg) [rad], paper symbol phi
      caster_angle: -0.08726646259971647
      # Right wheel: lean (inclination) angle of the kingpin, about x_c; positive tilts its top towards -y, inwards for a left wheel (the paper's example: 13 deg) [rad], paper symbol theta
      lean_angle: -0.22689280275926285
      # Right wheel: x_c of the point P where the kingpin axis meets the ground; positive is ahead of the wheel centre [m], paper symbol s_a
      kingpin_offset_x: 0.03
      # Right wheel: y_c of the point P where the kingpin axis meets the ground; negative is to the right, inboard of a left wheel [m], paper symbol s_b
      kingpin_offset_y: 0.02
      # Right wheel: static camber gamma0: the camber of the wheel as mounted on the knuckle, at delta = 0; positive tilts its spin axis up, the top of the wheel towards -y (inwards for a left wheel, which vehicle engineers call negative camber); 0: upright. Camber outputs include it [rad]
      static_camber: 0.0
      # Right wheel: static toe tau0: the road-wheel angle of the wheel as mounted on the knuckle, at delta = 0; positive heads it left, towards +y (toe-out for a left wheel); 0: straight ahead. Road-wheel angle outputs and inputs include it [rad]
      static_toe: 0.0
      # Right wheel: vertical load of the ground on the tyre at T, used for kingpin_moment while no tyre_wrench is in force (4000 N: the front-left load of a 1,600 kg car with 51 % on the front axle) [N], paper symbol F_z
      vertical_load: 4000.0
      # Right wheel: rack-end ball joint of the tie rod, (x, y, z) in the axle frame A with the rack centred (rack linkage) [m]
      tie_rod_inner: [-0.14, -0.38, -0.05]
      # Right wheel: steering-arm ball joint of the tie rod, (x, y, z) in A at delta = 0; it turns with the knuckle about the kingpin (rack linkage) [m]
      tie_rod_outer: [-0.14, -0.68, -0.05]
