# The force feel of one yoke as the controller runs it (issue 20).
std_msgs/Header header
string profile             # the profile in force (or being blended to)
bool on_safe_profile       # the flight link is stale: the safe profile
float64 blend              # weight of that profile in the force [0, 1]
string autopilot           # off | engaged | overridden (latched until re-engaged)
float64 autopilot_weight   # [0, 1]
float64 trim_neutral       # [rad]
float64 neutral            # neutral in force, with the autopilot [rad]
float64 dynamic_pressure   # filtered q [Pa]
float64 gradient_scale     # [-]
float64 damping_scale      # [-]
float64 cue_torque         # [N.m]
float64 shaker_level       # [0, 1]
float64 buffet_level       # [0, 1]
float64 ground_roll_level  # [0, 1]
bool flight_stale
bool autopilot_stale
bool trim_stale
