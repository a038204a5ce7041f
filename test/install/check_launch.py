#!/usr/bin/env python3
"""Watches a sim.launch run from an install space (started by install_check.py) and judges it.

Run with the install space's environment and ROS_MASTER_URI of that launch. Until the launch ends (it ends itself
after `duration` sim seconds) it records, per yoke, the first and the last /<yoke>/hw/state (cycle, stamp), asks
the pilot controller's dynamic_reconfigure server for its configuration, reads /robot_description, and finds the
processes of the suite to see where their programs and the nodelet library were loaded from. Lost messages do not
matter: the rate is (cycles advanced) / (sim time advanced) between the first and the last state seen, so a loaded
machine that runs the lockstep slower than real time still gives 1000 cycles per sim second.
Prints one line per finding and a JSON summary on the last line; exits 1 when a check fails.
"""
import argparse
import json
import os
import sys
import threading
import time

import rospy
from active_yoke.msg import YokeState

YOKES = ('pilot', 'copilot')


def suite_processes():
    """(cmdline, exe, mapped active_yoke libraries) of the processes started by roslaunch for this master."""
    port = os.environ['ROS_MASTER_URI'].rstrip('/').rsplit(':', 1)[-1]
    found = []
    for pid in filter(str.isdigit, os.listdir('/proc')):
        try:
            with open('/proc/%s/environ' % pid, 'rb') as f:
                env = f.read().split(b'\0')
            uri = next((e.decode(errors='replace') for e in env if e.startswith(b'ROS_MASTER_URI=')), '')
            if uri.rstrip('/').rsplit(':', 1)[-1] != port:  # roslaunch -p PORT may name the host differently
                continue
            with open('/proc/%s/cmdline' % pid, 'rb') as f:
                cmd = [a.decode(errors='replace') for a in f.read().split(b'\0') if a]
            exe = os.path.realpath('/proc/%s/exe' % pid)
            with open('/proc/%s/maps' % pid) as f:
                libs = sorted({line.split()[-1] for line in f if 'libactive_yoke' in line})
            found.append((cmd, exe, libs))
        except (OSError, IndexError):
            continue
    return found


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--prefix', required=True, help='the install prefix the suite must run from')
    ap.add_argument('--source', required=True, help='the source tree nothing may come from')
    ap.add_argument('--duration', type=float, required=True, help='sim seconds the launch runs [s]')
    ap.add_argument('--timeout', type=float, default=240.0, help='wall-clock bound on the wait [s]')
    args = ap.parse_args()

    lock = threading.Lock()
    seen = {y: {'first': None, 'last': None, 'count': 0} for y in YOKES}

    def on_state(msg, yoke):
        with lock:
            s = seen[yoke]
            sample = (msg.cycle, msg.header.stamp.to_sec(), msg.drive_state)
            if s['first'] is None:
                s['first'] = sample
            s['last'] = sample
            s['count'] += 1

    rospy.init_node('install_check', anonymous=True, disable_signals=True)
    subs = [rospy.Subscriber('/%s/hw/state' % y, YokeState, on_state, callback_args=y, queue_size=2000,
                             tcp_nodelay=True) for y in YOKES]
    failures = []
    findings = {}

    # dynamic_reconfigure through the installed python module and the nodelet's server
    start = time.monotonic()
    try:
        import dynamic_reconfigure.client
        client = dynamic_reconfigure.client.Client('/pilot/controller', timeout=60)
        config = client.get_configuration(timeout=30)
        findings['reconfigure_Ja'] = config['Ja']
        print('dynamic_reconfigure /pilot/controller: Ja = %g kg.m^2' % config['Ja'])
    except Exception as e:  # noqa: BLE001 (any failure is the finding)
        failures.append('dynamic_reconfigure of /pilot/controller failed: %r' % e)

    description = rospy.get_param('/robot_description', '')
    if '<robot' not in description:
        failures.append('/robot_description is not the URDF (from share/active_yoke/urdf)')

    procs = suite_processes()
    ours = [p for p in procs if any(a.startswith('__name:=') for a in p[0])]
    for cmd, exe, libs in ours:
        name = next(a for a in cmd if a.startswith('__name:='))[len('__name:='):]
        program = next((a for a in cmd if '/lib/active_yoke/' in a), exe)
        for path in [program] + libs:
            if '/active_yoke' in path and not os.path.realpath(path).startswith(os.path.realpath(args.prefix)):
                failures.append('%s runs %s, not from the install prefix' % (name, path))
            if os.path.realpath(path).startswith(os.path.realpath(args.source)):
                failures.append('%s uses %s from the source tree' % (name, path))
    findings['processes'] = sorted({next(a for a in c if a.startswith('__name:='))[8:] for c, _, _ in ours})
    print('suite processes: %s' % ', '.join(findings['processes']))
    if not any(libs for _, _, libs in ours):
        failures.append('no suite process has libactive_yoke_nodelets mapped (nodelets not loaded?)')

    # until the launch ends (the master goes away) or the wall-clock bound
    while time.monotonic() - start < args.timeout:
        try:
            rospy.get_master().getPid()
        except Exception:  # noqa: BLE001 (the master is gone: the launch ended)
            break
        time.sleep(0.5)
    else:
        failures.append('the launch did not end within %.0f s' % args.timeout)
    for s in subs:
        s.unregister()

    with lock:
        for y in YOKES:
            s = seen[y]
            if s['first'] is None or s['last'] is None:
                failures.append('no /%s/hw/state received' % y)
                continue
            cycles = s['last'][0] - s['first'][0]
            sim_time = s['last'][1] - s['first'][1]
            rate = cycles / sim_time if sim_time > 0 else 0.0
            findings[y] = {'cycles': cycles, 'sim_time': sim_time, 'rate_hz': rate, 'received': s['count'],
                           'last_cycle': s['last'][0], 'drive_state': s['last'][2]}
            print('%s: %d cycles in %.3f s of sim time = %.1f Hz (%d states received, last cycle %d)' %
                  (y, cycles, sim_time, rate, s['count'], s['last'][0]))
            if sim_time < 0.5 * args.duration:
                failures.append('%s: states seen over only %.3f s of sim time (%.1f s run)' %
                                (y, sim_time, args.duration))
            if abs(rate - 1000.0) > 1.0:
                failures.append('%s: %.2f cycles per sim second, 1000 expected' % (y, rate))
            if s['last'][2] != YokeState.DRIVE_ENABLED:
                failures.append('%s: drive state %d at the end (enabled = %d)' %
                                (y, s['last'][2], YokeState.DRIVE_ENABLED))

    for f in failures:
        print('FAIL: ' + f)
    print(json.dumps({'failures': failures, **findings}))
    rospy.signal_shutdown('done')
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
