#!/usr/bin/env bash
# The control-feel report of every shipped profile (config/profiles/*.yaml) on the simulated yoke: one JSON and
# three PNG figures per profile in OUT_DIR (default build/feel_report); exits non-zero when a profile fails.
#   scripts/feel_report.sh [OUT_DIR] [extra yoke_feel_test options, e.g. --torque-sensor-gain 1.3]
set -eo pipefail
# Installed (rosrun active_yoke feel_report.sh): the tool and the plot script beside it, the profiles in the share
# space, the report in ./feel_report.
here="$(cd "$(dirname "$0")" && pwd)"
if [ -f "$here/lib/common.sh" ]; then
  root="$(cd "$here/.." && pwd)"
  tool="$root/build/devel/lib/active_yoke/yoke_feel_test"
  plot="$root/scripts/plot_feel_test.py"
  default_out="$root/build/feel_report"
else
  root="$(rospack find active_yoke)" || { echo "feel_report: active_yoke not on the package path" >&2; exit 2; }
  tool="$here/yoke_feel_test"
  plot="$here/plot_feel_test.py"
  default_out="$PWD/feel_report"
fi
out="${1:-$default_out}"
shift || true
[ -x "$tool" ] || { echo "feel_report: build yoke_feel_test first (make -C build yoke_feel_test)" >&2; exit 2; }
mkdir -p "$out"
status=0
for f in "$root"/config/profiles/*.yaml; do
  name="$(basename "$f" .yaml)"
  "$tool" --profile "$f" --json "$out/$name.json" "$@" > "$out/$name.txt" || status=1
  /usr/bin/python3 "$plot" "$out/$name.json" -o "$out/$name" > /dev/null
  echo "$name: $(tail -1 "$out/$name.txt" | sed 's/.*: //')  ($out/$name.json, ${name}_{sweep,release,table}.png)"
done
exit $status
