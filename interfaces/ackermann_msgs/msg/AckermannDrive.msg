# Driving command of a car-like vehicle with Ackermann steering.

# Yaw of a virtual wheel at the centre of the front axle (a bicycle model), rad, positive left;
# not the angle of the steering wheel.
float32 steering_angle
# Rate limit of the steering angle, rad/s; 0: as fast as possible.
float32 steering_angle_velocity

# Speed at the vehicle's centre of rotation, m/s, negative in reverse.
float32 speed
# Limit of its rate of change, m/s^2; 0: as fast as possible.
float32 acceleration
# Limit of the rate of change of the acceleration, m/s^3; 0: as fast as possible.
float32 jerk
