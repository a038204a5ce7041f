#!/usr/bin/env bash
# Flies FlightGear once with the simulated bench as its control loading and records it (docs/flightgear.md, "Flown
# on this machine"): flight.launch in real time with the light aircraft's force feel (profile light_aircraft_pitch)
# and a pilot model flying pitch doublets through the yoke, then hands relaxed while FlightGear's KAP140 autopilot
# (engaged here at 80 s over FlightGear's telnet server) back-drives the yoke, then a push that overrides it
# (config/scenarios/flight_doublet_autopilot.yaml, the yokes uncoupled); fgfs headless under Xvfb on the three generic
# links, a screenshot of FlightGear's window during the first doublet, the bag, and a plot of the yoke, the elevator
# sent, the autopilot's target and the aircraft's pitch (scripts/plot_flight.py). Not in CI: FlightGear is 2.9 GB and needs about 2 GB of memory.
#   scripts/fly_flightgear.sh [output dir, default output/flight]     (FG_ROOT, FGFS_EXTRA may be set)
# Needs: apt-get install flightgear xvfb xauth libgl1-mesa-dri imagemagick; the package built (scripts/test.sh or
# the README's build).
set -eo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if [ -f "$here/lib/common.sh" ]; then
  source "$here/lib/common.sh"
  ay_devel_env
  plot="$AY_ROOT/scripts/plot_flight.py"
  default_out="$AY_ROOT/output/flight"
else  # installed (rosrun active_yoke fly_flightgear.sh): the package on the package path
  ay_log() { printf '\033[1m[active_yoke]\033[0m %s\n' "$*"; }
  ay_die() { printf '[active_yoke] ERROR: %s\n' "$*" >&2; exit 1; }
  AY_ROOT="$(rospack find active_yoke)" || ay_die "active_yoke not on the package path: source <prefix>/setup.bash"
  plot="$here/plot_flight.py"
  default_out="$PWD/output/flight"
fi
OUT="${1:-$default_out}"
FG_ROOT="${FG_ROOT:-/usr/share/games/flightgear}"
export PATH="$PATH:/usr/games"   # Debian installs fgfs there
DURATION=115
SCENARIO="${SCENARIO:-flight_doublet_autopilot.yaml}"
PROFILE="${PROFILE:-light_aircraft_pitch}"
mkdir -p "$OUT"
command -v fgfs >/dev/null || ay_die "fgfs not found: apt-get install flightgear xvfb xauth libgl1-mesa-dri"
command -v xvfb-run >/dev/null || ay_die "xvfb-run not found: apt-get install xvfb xauth"

# FlightGear reads protocol files only from $FG_ROOT/Protocol.
for f in "$AY_ROOT"/flightgear/Protocol/*.xml; do
  if ! cmp -s "$f" "$FG_ROOT/Protocol/$(basename "$f")"; then
    sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo cp "$f" "$FG_ROOT/Protocol/"
  fi
done

# FlightGear first: on a loaded machine it needs minutes before it flies, and the pilot scenario's clock starts with
# the suite. A display number no X server holds (a killed Xvfb leaves its lock behind and the next one fails).
disp=99
while [ -e "/tmp/.X$disp-lock" ] && [ "$disp" -gt 50 ]; do disp=$((disp - 1)); done
ay_log "fgfs (c172p over KSFO at 3000 ft, 100 kt) on display :$disp"
DBUS_FATAL_WARNINGS=0 xvfb-run -n "$disp" -s "-screen 0 1024x768x24" fgfs \
  --aircraft=c172p --fdm=jsb --airport=KSFO --in-air --altitude=3000 --vc=100 --heading=280 --timeofday=noon \
  --disable-sound --disable-terrasync --disable-ai-models --max-fps=20 \
  --generic=socket,out,30,127.0.0.1,5701,udp,active_yoke-out \
  --generic=socket,in,30,,5702,udp,active_yoke-in \
  --generic=socket,in,30,,5703,udp,active_yoke-in-ap --telnet=5401 \
  ${FGFS_EXTRA:-} > "$OUT/fgfs.log" 2>&1 &
fg_pid=$!

# Until its flight model flies: the telnet server answers and the simulation clock runs with the aircraft airborne.
ay_log "waiting for FlightGear to fly (up to ${FG_WAIT:-900} s)"
/usr/bin/python3 - "${FG_WAIT:-900}" <<'PY' || { kill "$fg_pid" 2>/dev/null; pkill -x fgfs; ay_die "FlightGear did not fly in time (see $OUT/fgfs.log)"; }
import re, socket, sys, time
deadline = time.time() + float(sys.argv[1])
def get(s, prop):
    s.sendall(("get %s\r\n" % prop).encode())
    buf = b""
    while b"\n" not in buf:
        buf += s.recv(4096)
    m = re.search(r"'([-0-9.eE+]+)'", buf.decode(errors="replace"))
    return float(m.group(1)) if m else float("nan")
while time.time() < deadline:
    try:
        with socket.create_connection(("127.0.0.1", 5401), timeout=10) as s:
            s.settimeout(10)
            while time.time() < deadline:
                t, kt = get(s, "/sim/time/elapsed-sec"), get(s, "/velocities/airspeed-kt")
                if t > 10 and kt > 40:
                    print("FlightGear flies: sim time %.1f s, %.0f kt" % (t, kt))
                    sys.exit(0)
                time.sleep(2)
    except OSError:
        time.sleep(5)
sys.exit(1)
PY

ay_log "flight.launch (simulated bench, $DURATION s) -> $OUT"
roslaunch active_yoke flight.launch scenario:="$SCENARIO" profile:="$PROFILE" record:=true bag:="$OUT/flight.bag" \
  duration:=$DURATION output:=log > "$OUT/roslaunch.log" 2>&1 &
launch_pid=$!

sleep 47   # the first doublet is at 45 s of the suite's run
# FlightGear's own screen-capture command over its telnet server (an X client would need xvfb-run's auth file).
/usr/bin/python3 - "$OUT" <<'PY' || ay_log "no screenshot (FlightGear's telnet server did not answer)"
import socket, sys, time
s = socket.create_connection(("127.0.0.1", 5401), timeout=10)
s.sendall(("set /sim/paths/screenshot-dir %s\r\nrun screen-capture\r\n" % sys.argv[1]).encode())
time.sleep(8)
PY
# The autopilot at 80 s of the suite's run (the scenario's hands-relaxed phase): the KAP140's roll and pitch axes,
# engaged by property as a pilot's button would; the feel back-drives the yoke until the pilot's push at 100 s.
sleep 20
ay_log "engaging FlightGear's autopilot (KAP140 roll and pitch axes)"
/usr/bin/python3 - <<'PY' || ay_log "the autopilot was not engaged (FlightGear's telnet server did not answer)"
import socket, time
s = socket.create_connection(("127.0.0.1", 5401), timeout=10)
s.sendall(b"set /autopilot/KAP140/locks/roll-axis true\r\nset /autopilot/KAP140/locks/pitch-axis true\r\n")
time.sleep(2)
PY
wait "$launch_pid" || true
pkill -P "$fg_pid" 2>/dev/null || true
kill "$fg_pid" 2>/dev/null || true
pkill -x fgfs 2>/dev/null || true
wait "$fg_pid" 2>/dev/null || true

/usr/bin/python3 "$plot" "$OUT/flight.bag" -o "$OUT/flight.png"
ay_log "done: $OUT/flight.png, FlightGear's window $OUT/fgfs-*.png, $OUT/flight.bag, logs in $OUT"
