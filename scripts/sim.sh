#!/usr/bin/env bash
# The README's run command: installs what is missing, builds, then runs the main job:
#   1. the scenario through the core simulator (`yoke_sim`, no ROS master): CSV + PNG + summary;
#   2. the simulated two-yoke bench (`roslaunch active_yoke sim.launch`, mock hardware, real-time clock) with the
#      same pilot session on the pilot yoke, recorded to a bag, then a session report (PNG figures + text).
# Usage: scripts/sim.sh [SCENARIO] [roslaunch args...]     e.g. scripts/sim.sh fig7_clench_pd controller:=pd Ja:=0.1
# Output goes to ./output (or $AY_OUTPUT).
# Installed (`rosrun active_yoke sim.sh`, from an install space): nothing is built; the package is found on the
# package path, the programs beside this script, and the output goes to ./output of the current directory.
set -eo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if [ -f "$here/lib/common.sh" ]; then
  source "$here/lib/common.sh"
  installed=0
else
  ay_log() { printf '\033[1m[active_yoke]\033[0m %s\n' "$*"; }
  ay_die() { printf '[active_yoke] ERROR: %s\n' "$*" >&2; exit 1; }
  AY_ROOT="$(rospack find active_yoke)" || ay_die "active_yoke not on the package path: source <prefix>/setup.bash"
  installed=1
fi

scenario="${1:-fig15_pilot_session}"
[ $# -gt 0 ] && shift
scenario_file="$AY_ROOT/config/scenarios/$scenario.yaml"
[ -f "$scenario_file" ] || ay_die "no scenario $scenario_file (see config/scenarios/)"

if [ "$installed" = 1 ]; then
  out="${AY_OUTPUT:-$PWD/output}"
  yoke_sim="$here/yoke_sim"
  plot_csv="$here/plot_csv.py"
  session_report="$here/session_report.py"
else
  out="${AY_OUTPUT:-$AY_ROOT/output}"
  ay_install_deps
  ay_build
  ay_devel_env
  yoke_sim="$AY_BUILD/devel/lib/active_yoke/yoke_sim"
  plot_csv="$AY_ROOT/scripts/plot_csv.py"
  session_report="$AY_ROOT/scripts/session_report.py"
fi
mkdir -p "$out"

ay_log "1/2 core simulation of $scenario (yoke_sim)"
"$yoke_sim" "$scenario_file" --csv "$out/$scenario.csv" | tee "$out/$scenario.summary.txt"
python3 "$plot_csv" "$out/$scenario.csv" -o "$out/$scenario.png" --title "$scenario (yoke_sim)"
ay_log "wrote $out/$scenario.csv, $out/$scenario.png, $out/$scenario.summary.txt"

if [ "${AY_SKIP_ROS:-0}" = "1" ]; then exit 0; fi
# The bench runs the scenario's own controller and impedance, so both halves of the job show the same session.
# A scenario's yoke_overrides.compensate_yoke (Fig. 7: false, the paper's setting) goes to the bench too.
read -r duration controller Ja Da Ka compensate < <(python3 - "$scenario_file" <<'PY'
import os, sys, yaml
s = yaml.safe_load(open(sys.argv[1]))
a = s.get("admittance", {}) or {}
ctrl = os.path.splitext(os.path.basename(s.get("controller", "pd.yaml")))[0]
c = (s.get("yoke_overrides", {}) or {}).get("compensate_yoke")
print(s.get("duration", 15), ctrl, a.get("Ja", ""), a.get("Da", ""), a.get("Ka", ""),
      "default" if c is None else str(bool(c)).lower())
PY
)
compensate_arg=()
[ "$compensate" = "default" ] || compensate_arg=(compensate_yoke:="$compensate")
# A force-feel scenario (issue 20) has its simulator inputs in config/scenarios/feel/<scenario>.yaml: both yokes
# fly it with the profile named there, and scripts/feel_player.py plays the inputs (the core simulation of step 1
# runs the same pilot without the feel).
feel_file="$AY_ROOT/config/scenarios/feel/$scenario.yaml"
feel_args=()
if [ -f "$feel_file" ]; then
  profile="$(python3 -c 'import sys, yaml; print(yaml.safe_load(open(sys.argv[1]))["profile"])' "$feel_file")"
  feel_args=(profile:="$profile" copilot_scenario:="$scenario.yaml")
  feel_player="$here/feel_player.py"
  ay_log "force feel: profile $profile on both yokes, inputs from $feel_file"
fi
bag="$out/${scenario}_session.bag"
ay_log "2/2 simulated two-yoke bench: roslaunch active_yoke sim.launch scenario:=$scenario ($duration s, recording $bag)"
rm -f "$bag" "$bag.active"
# roslaunch starts its own master when none runs; the launch ends by itself after `duration` (a required node).
player_pid=""
if [ ${#feel_args[@]} -gt 0 ]; then
  # It waits for the master roslaunch starts; stopped (by its pid) when the launch ends.
  python3 "$feel_player" "$feel_file" >"$out/${scenario}_feel_player.log" 2>&1 &
  player_pid=$!
fi
launch_ok=1
roslaunch active_yoke sim.launch scenario:="$scenario.yaml" controller:="$controller" \
    Ja:="$Ja" Da:="$Da" Ka:="$Ka" "${compensate_arg[@]}" "${feel_args[@]}" record:=true bag:="$bag" \
    duration:="$duration" "$@" >"$out/${scenario}_roslaunch.log" 2>&1 || launch_ok=0
[ -n "$player_pid" ] && { kill "$player_pid" 2>/dev/null || true; wait "$player_pid" 2>/dev/null || true; }
if [ "$launch_ok" = 0 ]; then
  tail -30 "$out/${scenario}_roslaunch.log" >&2
  ay_die "sim.launch failed (log: $out/${scenario}_roslaunch.log)"
fi
for _ in $(seq 50); do [ -f "$bag" ] && break; sleep 0.2; done
[ -f "$bag" ] || ay_die "no bag was written (log: $out/${scenario}_roslaunch.log)"
python3 "$session_report" "$bag" -o "$out/${scenario}_report"
ay_log "session report: $out/${scenario}_report/"
