# Motor torque command from the controller, one per YokeState.
std_msgs/Header header
uint64 cycle             # the YokeState.cycle this command answers
float64 torque           # commanded motor torque at the gear output [N.m]
