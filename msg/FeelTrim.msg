# Trim commands (issue 20), checked for staleness (a stale message stops the trim: the neutral holds).
std_msgs/Header header
int8 NONE = 0
int8 UP = 1
int8 DOWN = -1
int8 command       # trim switch: UP / DOWN move the neutral at the profile's trim rate, NONE holds
bool has_target    # slew the neutral to `target` at the profile's jump rate
float64 target     # [rad]
bool release       # trim release held: the force resets around the current position
