#!/usr/bin/python3
"""Plays a feel-input timeline (config/scenarios/feel/<scenario>.yaml) to the yokes' force feel, as a simulator
bridge would: /<yoke>/feel/flight_state, /<yoke>/feel/autopilot, /<yoke>/feel/trim every `period` seconds of ROS
time (sim time in lockstep), stamped with it. A segment {from, to, flight|autopilot|trim: {...}} is published
while from <= t < to; outside every segment of a kind nothing is published, so that input goes stale as a lost
link would. scripts/sim.sh starts it for a scenario that has such a file.
  feel_player.py FILE [--yokes pilot copilot]
File keys: profile (for sim.sh), period [s] (0.02), timeline: [{from [s], to [s], flight: {q [Pa],
airspeed [m/s], stall_warning, on_ground, buffet [0-1], ground_roll [0-1]} | autopilot: {engaged, position [rad]}
| trim: {command (1 up, 0, -1 down), target [rad] (has_target), release}}]."""
import argparse
import sys

import yaml

import rospy
from active_yoke.msg import FeelAutopilot, FeelFlightState, FeelTrim

KINDS = {'flight': FeelFlightState, 'autopilot': FeelAutopilot, 'trim': FeelTrim}
FIELDS = {'flight': {'q': 'dynamic_pressure', 'airspeed': 'airspeed', 'stall_warning': 'stall_warning',
                     'on_ground': 'on_ground', 'buffet': 'buffet', 'ground_roll': 'ground_roll'},
          'autopilot': {'engaged': 'engaged', 'position': 'position'},
          'trim': {'command': 'command', 'target': 'target', 'release': 'release'}}


def load(path):
    with open(path) as f:
        doc = yaml.safe_load(f) or {}
    unknown = set(doc) - {'profile', 'period', 'timeline', 'description'}
    if unknown:
        sys.exit('%s: unknown keys %s' % (path, sorted(unknown)))
    period = float(doc.get('period', 0.02))
    if not 0.001 <= period <= 1.0:
        sys.exit('%s: period = %g: must be in [0.001, 1] [s]' % (path, period))
    segments = []
    for i, seg in enumerate(doc.get('timeline', [])):
        kinds = [k for k in seg if k in KINDS]
        if len(kinds) != 1 or set(seg) - {'from', 'to'} - set(kinds):
            sys.exit('%s: timeline[%d]: needs from, to and exactly one of %s' % (path, i, sorted(KINDS)))
        kind = kinds[0]
        values = seg[kind] or {}
        bad = set(values) - set(FIELDS[kind])
        if bad:
            sys.exit('%s: timeline[%d].%s: unknown keys %s' % (path, i, kind, sorted(bad)))
        t0, t1 = float(seg['from']), float(seg['to'])
        if not 0.0 <= t0 < t1:
            sys.exit('%s: timeline[%d]: from = %g, to = %g: must be 0 <= from < to [s]' % (path, i, t0, t1))
        segments.append((t0, t1, kind, values))
    return period, segments


def message(kind, values, stamp):
    m = KINDS[kind]()
    m.header.stamp = stamp
    if kind == 'flight':
        m.on_ground = True
    for key, value in values.items():
        setattr(m, FIELDS[kind][key], value)
    if kind == 'trim':
        m.has_target = 'target' in values
    return m


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('file')
    ap.add_argument('--yokes', nargs='+', default=['pilot', 'copilot'])
    args = ap.parse_args(rospy.myargv()[1:])
    period, segments = load(args.file)
    rospy.init_node('feel_player')
    pubs = {(y, k): rospy.Publisher('/%s/feel/%s' % (y, 'flight_state' if k == 'flight' else k), KINDS[k],
                                    queue_size=10) for y in args.yokes for k in KINDS}
    rate = rospy.Rate(1.0 / period)
    while not rospy.is_shutdown():
        now = rospy.Time.now()
        t = now.to_sec()
        for t0, t1, kind, values in segments:
            if t0 <= t < t1:
                m = message(kind, values, now)
                for y in args.yokes:
                    pubs[(y, kind)].publish(m)
        try:
            rate.sleep()
        except rospy.ROSInterruptException:
            break


if __name__ == '__main__':
    main()
