# The monitor's verdict on one yoke, published after every hardware state it judged: the heartbeat the hardware
# (and the controller) consume. The drive is not enabled before a verdict that judged a real sample, and is
# disabled when the newest verdict is older than safety.verdict_timeout (a dead, unloaded or starved monitor).
std_msgs/Header header
uint64 cycle             # YokeState.cycle of the newest state judged
uint64 samples_judged    # states judged since the monitor started (0: it has not judged a sample yet)
bool tripped             # latched trip in force
uint8 reason             # SafetyState.REASON_*
uint64 trip_cycle        # the cycle of the sample that violated the limit (when tripped)
uint32 sender            # senderId() of the publishing monitor's resolved name: only ~monitor_publisher's count
uint32 run_id            # YokeState.run_id of the state judged: a verdict on another run of the hardware is no heartbeat
uint32 monitor_run       # random per start of the monitor, never 0
uint32 resets            # successful safety/reset calls since this monitor started: the hardware keeps a trip
                         # latched until a verdict shows a reset (a reloaded monitor's "not tripped" does not clear it)
