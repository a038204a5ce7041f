# The autopilot's state and the yoke position it commands (issue 20). Checked for staleness: a stale message
# counts as not engaged. An override by the pilot disengages the back-drive until engaged goes false and true again.
std_msgs/Header header
bool engaged
float64 position   # commanded yoke position [rad] (the autopilot's elevator or aileron command mapped to the yoke)
