#!/usr/bin/env bash
# Flies the force-feel scenarios of scripts/sim.sh (feel_trim, feel_autopilot, feel_shaker, feel_q_schedule) on
# both yokes of sim.launch in lockstep, each with every shipped profile (or the pairs given), with
# scripts/feel_player.py playing the scenario's simulator inputs and scripts/feel_scenario_recorder.py recording
# both yokes (no cycle lost: the clock waits for its acknowledgements) and checking what the scenario must show.
#   scripts/fly_feel_scenarios.sh [OUT_DIR] [SCENARIO:PROFILE ...]     (default build/feel_scenarios, all 12 pairs)
# Writes OUT_DIR/<scenario>_<profile>.{png,json,log}; exits non-zero when a check fails. Needs the build (make all).
set -eo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
out="${1:-$root/build/feel_scenarios}"
[ $# -gt 0 ] && shift
pairs=("$@")
if [ ${#pairs[@]} = 0 ]; then
  for s in feel_trim feel_autopilot feel_shaker feel_q_schedule; do
    for f in "$root"/config/profiles/*.yaml; do pairs+=("$s:$(basename "$f" .yaml)"); done
  done
fi
[ -f "$root/build/devel/setup.bash" ] && source "$root/build/devel/setup.bash"
mkdir -p "$out"
port="${FEEL_SCENARIOS_PORT:-11471}"
export ROS_MASTER_URI="http://localhost:$port"
status=0
for pair in "${pairs[@]}"; do
  scenario="${pair%%:*}" profile="${pair#*:}"
  duration="$(python3 -c 'import sys, yaml; print(yaml.safe_load(open(sys.argv[1]))["duration"])' "$root/config/scenarios/$scenario.yaml")"
  log="$out/${scenario}_${profile}.log"
  roscore -p "$port" > "$log" 2>&1 &
  core=$!
  for _ in $(seq 100); do rosparam list > /dev/null 2>&1 && break; sleep 0.2; done
  # Read by the lockstep clock at its start (sim.launch sets them only with record:=true).
  rosparam set /lockstep_clock/wait_for_subscriber /feel_scenario_recorder
  rosparam set /lockstep_clock/recorder_ack /feel_scenario_recorder/ack
  rosparam set /lockstep_clock/wait_for_subscriber_timeout 600.0
  rosparam set /lockstep_clock/recorder_timeout 600.0
  # Before the player and the recorder start: they must run on the lockstep clock (sim.launch sets it too, later).
  rosparam set /use_sim_time true
  roslaunch active_yoke sim.launch lockstep:=true profile:="$profile" scenario:="$scenario.yaml" \
      copilot_scenario:="$scenario.yaml" output:=log >> "$log" 2>&1 &
  launch=$!
  /usr/bin/python3 "$here/feel_player.py" "$root/config/scenarios/feel/$scenario.yaml" >> "$log" 2>&1 &
  player=$!
  rc=0
  /usr/bin/python3 "$here/feel_scenario_recorder.py" --scenario "$scenario" --profile "$profile" --end "$duration" --out "$out" \
      > "$out/${scenario}_${profile}.txt" 2>&1 || rc=$?
  kill -INT "$launch" 2>/dev/null || true
  wait "$launch" 2>/dev/null || true
  kill "$player" "$core" 2>/dev/null || true
  wait "$player" "$core" 2>/dev/null || true
  if [ "$rc" != 0 ] || ! python3 -c 'import json, sys; sys.exit(0 if json.load(open(sys.argv[1]))["pass"] else 1)' \
      "$out/${scenario}_${profile}.json" 2>/dev/null; then
    status=1
    echo "$scenario $profile: FAIL ($out/${scenario}_${profile}.txt)"
  else
    echo "$scenario $profile: PASS ($out/${scenario}_${profile}.png)"
  fi
done
exit $status
