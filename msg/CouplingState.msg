# State of the pilot/copilot coupling.
std_msgs/Header header
uint8 MODE_INDEPENDENT = 0
uint8 MODE_RIGID = 1
uint8 MODE_SPRING = 2
uint8 MODE_PRIORITY = 3
uint8 mode               # mode in force (may differ from the requested one after a fallback)
uint8 requested_mode     # mode requested by configuration or reconfigure
string priority          # yoke that has priority ("pilot", "copilot") or "" when none
bool dual_input          # both pilots push against each other beyond the threshold
bool link_healthy        # both yokes' states are fresh
string alert             # human-readable alert, empty when none
float64 torque_pilot     # measured torque of the pilot yoke [N.m]
float64 torque_copilot   # measured torque of the copilot yoke [N.m]
