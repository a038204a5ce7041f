# What the flight simulator says that the force feel needs (issue 20; a FlightGear bridge publishes it).
# Its stamp is checked for staleness: a stale or lost link fades the feel to the safe profile and stops every cue.
std_msgs/Header header
float64 dynamic_pressure   # q [Pa], >= 0 (FlightGear: /fdm/jsbsim/aero/qbar-psf x 47.88)
float64 airspeed           # indicated airspeed [m/s] (informative; the schedule uses q)
bool stall_warning         # the stall-warning device is on (gates the stick shaker)
bool on_ground             # weight on wheels (gates ground roll; air-only cues are off on the ground)
float64 buffet             # buffet intensity [0, 1]
float64 ground_roll        # ground-roll (runway rumble) intensity [0, 1]
