#!/usr/bin/python3
"""The feel test on the running suite or a live yoke (launch/feel_test.launch): records every yoke's hw/state
(every cycle: in lockstep the clock waits for this node to subscribe before cycle 0 and stays at most
recorder_window cycles ahead of its acknowledgements on ~ack), and once the session's clock reaches --end writes
OUT/<yoke>.csv (t, theta, omega, torque) and runs yoke_feel_test --recording on each, so that the recorded
position and force get the same tests, references, JSON (OUT/<yoke>.json) and figures (OUT/<yoke>_*.png) as the
core simulator's report; OUT/summary.json holds every yoke's verdict.
  feel_test_recorder.py --plan PLAN.yaml --out DIR --profile P [--yokes pilot copilot] [--coupling independent|rigid]
      [--coupling independent|rigid|spring] [--force rig|sensor] [--force-from YOKE] [--clock session|first] [--exit]
      [-- extra yoke_feel_test options]
PLAN.yaml (yoke_feel_test --write-scenario) gives the end and the options the plan was written with (tool_args).
--clock first: the session's clock starts at the first sample (real time: stamps are wall time); session (the
default, lockstep): the stamps are the session's clock.
--force-from YOKE: the force is the rig's on YOKE (rigid coupling: the rig flies the pilot's yoke, the copilot's
is analysed against the pilot's force; spring coupling: only YOKE is analysed, against the spring-coupled pair's
references)."""
import argparse
import json
import os
import subprocess
import sys
import threading

import yaml

import rospy
import roslib.packages
from std_msgs.msg import UInt64
from active_yoke.msg import YokeState


def tool(name):
    found = roslib.packages.find_node('active_yoke', name)
    if not found:
        sys.exit('feel_test_recorder: %s not found (build it: make -C build %s)' % (name, name))
    return found[0]


def main():
    argv = rospy.myargv()[1:]
    extra = []
    if '--' in argv:
        i = argv.index('--')
        argv, extra = argv[:i], argv[i + 1:]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--out', required=True)
    ap.add_argument('--plan', required=True)
    ap.add_argument('--end', type=float, default=0.0, help='the session time to stop recording at [s] (default: the plan\'s)')
    ap.add_argument('--clock', default='session', choices=['session', 'first'])
    ap.add_argument('--profile', required=True)
    ap.add_argument('--yokes', nargs='+', default=['pilot', 'copilot'])
    ap.add_argument('--coupling', default='independent', choices=['independent', 'rigid', 'spring'])
    ap.add_argument('--force', default='rig', choices=['rig', 'sensor'])
    ap.add_argument('--force-from', default='')
    ap.add_argument('--exit', action='store_true', help='end (and with required="true" the launch) when done')
    args = ap.parse_args(argv)
    with open(args.plan) as f:
        plan = yaml.safe_load(f) or {}
    extra = [str(a) for a in plan.get('tool_args', [])] + extra
    # A plan for the spring-coupled pair has its rig path against the pair's force (yoke_feel_test --coupling
    # spring --write-scenario): analysed under any other coupling, or another plan under spring, the rig's force
    # would be computed on a path that was not flown.
    if (plan.get('coupling', '') == 'spring') != (args.coupling == 'spring'):
        sys.exit('feel_test_recorder: --coupling %s with a plan written for coupling %s (%s): write the plan with the '
                 'same coupling (yoke_feel_test --coupling spring --write-scenario DIR)'
                 % (args.coupling, plan.get('coupling', 'independent or rigid'), args.plan))
    if args.end <= 0:
        args.end = float(plan.get('end', 0.0))
    if not args.end > 0:
        sys.exit('feel_test_recorder: --end = %g: must be > 0 [s]' % args.end)
    os.makedirs(args.out, exist_ok=True)
    # A summary of an earlier session in OUT would read as this one's to whoever waits for it (feel_test_suite.py).
    for stale in ['summary.json'] + [y + '.json' for y in args.yokes]:
        if os.path.exists(os.path.join(args.out, stale)):
            os.remove(os.path.join(args.out, stale))
    rospy.init_node('feel_test_recorder')
    lock = threading.Lock()
    rows = {y: [] for y in args.yokes}
    last = {y: -1 for y in args.yokes}
    origin = [None]
    quiet_n = [0]
    done = threading.Event()
    ack = rospy.Publisher('~ack', UInt64, queue_size=100)

    def on_state(y):
        def cb(m):
            with lock:
                if m.cycle <= last[y] and last[y] >= 0:
                    return  # cycle 0 re-sent by the lockstep clock once this node listens
                last[y] = m.cycle
                if origin[0] is None:
                    origin[0] = m.header.stamp.to_sec() if args.clock == 'first' else 0.0
                    rospy.loginfo('feel_test_recorder: recording from %.3f s; the plan runs to %.3f s', origin[0], args.end)
                t = m.header.stamp.to_sec() - origin[0]
                if t <= args.end:
                    rows[y].append((t, m.theta_y, m.omega_y, m.torque_measured))
                low = min(last.values())
                finished = all(r and r[-1][0] >= args.end - 1e-3 for r in rows.values())
            if low >= 0 and low % 20 == 0:
                ack.publish(UInt64(low))
            if finished:
                done.set()
        return cb

    subs = [rospy.Subscriber('/%s/hw/state' % y, YokeState, on_state(y), queue_size=100000, tcp_nodelay=True)
            for y in args.yokes]
    # The clock may have gone past cycle 0 before this node was connected (on a loaded machine it can give up waiting
    # for it), then it waits at recorder_window cycles for an acknowledgement of a cycle this node never saw:
    # with no sample for 1 s (wall), acknowledge the clock's own cycle so that it goes on (the cycles already past
    # are lost, before the plan's lead ends they do not matter; a gap later fails the analysis).
    quiet = 0
    while not done.wait(0.2):
        if rospy.is_shutdown():
            return
        with lock:
            n = sum(len(r) for r in rows.values())
        quiet = quiet + 1 if n == quiet_n[0] else 0
        quiet_n[0] = n
        if quiet >= 5 and args.clock == 'session':
            ack.publish(UInt64(int(round(rospy.get_rostime().to_sec() * 1000.0))))
    # The subscriptions stay: the callbacks keep acknowledging, so the lockstep clock runs on while the reports are
    # written (rows past --end are not kept).
    feel_test = tool('yoke_feel_test')
    plot = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'plot_feel_test.py')
    summary = {'profile': args.profile, 'coupling': args.coupling, 'force': args.force, 'end': args.end, 'yokes': {}}
    for y in args.yokes:
        csv = os.path.join(args.out, y + '.csv')
        with open(csv, 'w') as f:
            f.write('t,theta,omega,torque\n')
            for r in rows[y]:
                f.write('%.6f,%.9g,%.9g,%.9g\n' % r)
    for y in args.yokes:
        if args.coupling == 'spring' and args.force_from and y != args.force_from:
            # The spring-coupled copilot's yoke does not reach the travel: the rig's yoke is analysed (yoke_feel_test).
            summary['yokes'][y] = {'exit': None, 'pass': None, 'samples': len(rows[y]), 'analysed': False,
                                   'first': rows[y][0][0] if rows[y] else None, 'json': None}
            continue
        out = os.path.join(args.out, y + '.json')
        cmd = [feel_test, '--profile', args.profile, '--json', out, '--recording', os.path.join(args.out, y + '.csv'),
               '--force', args.force, '--coupling', args.coupling, '--yoke', y] + extra
        if args.force_from and args.force_from != y:
            cmd += ['--force-recording', os.path.join(args.out, args.force_from + '.csv')]
        res = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
        with open(os.path.join(args.out, y + '.txt'), 'w') as f:
            f.write(res.stdout)
        rospy.loginfo('feel_test_recorder: %s: %s', y, res.stdout.strip().splitlines()[-1] if res.stdout.strip() else '')
        if os.path.exists(out) and os.path.exists(plot):
            subprocess.run(['/usr/bin/python3', plot, out, '-o', os.path.join(args.out, y)],
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        summary['yokes'][y] = {'exit': res.returncode, 'pass': res.returncode == 0, 'samples': len(rows[y]),
                               'first': rows[y][0][0] if rows[y] else None,
                               'json': out}
    with open(os.path.join(args.out, 'summary.json.tmp'), 'w') as f:
        json.dump(summary, f, indent=1)
    os.replace(os.path.join(args.out, 'summary.json.tmp'), os.path.join(args.out, 'summary.json'))
    rospy.loginfo('feel_test_recorder: %s', json.dumps(summary))
    if not args.exit:
        rospy.spin()


if __name__ == '__main__':
    main()
