# Torque the coupling node adds to one yoke's admittance input.
std_msgs/Header header
uint64 cycle             # YokeState.cycle of the states it was computed from
float64 torque           # added to C_mes at the admittance input [N.m]
uint8 mode               # CouplingState mode constant in force
uint32 sender            # the coupling node's resolved name hashed (core/safety/sender_identity.h): who may speak when it shares a manager
