# A time-stamped driving command of a car-like vehicle.
std_msgs/Header header
AckermannDrive drive
