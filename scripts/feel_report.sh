#!/usr/bin/env bash
# The control-feel report of every shipped profile (config/profiles/*.yaml) on the simulated yoke: one JSON and
# three PNG figures per profile in OUT_DIR (default build/feel_report); exits non-zero when a profile fails.
#   scripts/feel_report.sh [OUT_DIR] [extra yoke_feel_test options, e.g. --torque-sensor-gain 1.3]
set -eo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/build/feel_report}"
shift || true
tool="$root/build/devel/lib/active_yoke/yoke_feel_test"
[ -x "$tool" ] || { echo "feel_report: build yoke_feel_test first (make -C build yoke_feel_test)" >&2; exit 2; }
mkdir -p "$out"
status=0
for f in "$root"/config/profiles/*.yaml; do
  name="$(basename "$f" .yaml)"
  "$tool" --profile "$f" --json "$out/$name.json" "$@" > "$out/$name.txt" || status=1
  /usr/bin/python3 "$root/scripts/plot_feel_test.py" "$out/$name.json" -o "$out/$name" > /dev/null
  echo "$name: $(tail -1 "$out/$name.txt" | sed 's/.*: //')  ($out/$name.json, ${name}_{sweep,release,table}.png)"
done
exit $status
