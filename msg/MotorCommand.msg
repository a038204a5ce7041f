# Motor torque command from the controller, one per YokeState.
std_msgs/Header header
uint64 cycle             # the YokeState.cycle this command answers
float64 torque           # commanded motor torque at the gear output [N.m]
uint32 sender            # senderId() (core/safety/sender_identity.h) of the publishing controller's resolved name:
                         # the hardware and the monitor take commands only from ~authorized_publisher
