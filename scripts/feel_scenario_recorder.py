#!/usr/bin/python3
"""Records a force-feel scenario of scripts/sim.sh flown by both yokes (scripts/fly_feel_scenarios.sh, lockstep:
the clock waits for this node's acknowledgements on ~ack), then checks what the scenario must show, with the
numbers the profile gives, and draws it: OUT/<name>.png, OUT/<name>.json (the checks, each with measured,
expected, tolerance, pass).
  feel_scenario_recorder.py --scenario feel_trim --profile light_aircraft_pitch --end 15 --out DIR [--name NAME]
Checks (both yokes):
  feel_trim        the neutral moves at trim.rate while trim up is held (3-8 s) and the held yoke moves with it;
                   after the release (10-10.5 s) the neutral is where the yoke is (clamped to the trim range); the
                   trim target 0 (12 s) is reached
  feel_autopilot   engaged and back-driven to +0.1 and -0.05 rad; overridden by the push (9 s) and latched; off at
                   12.9 s; engaged again at 15.9 s
  feel_shaker      with a shaker enabled for the air: none before 4 s, full level during the stall warning (4.5-7 s),
                   none after 7.5 s, none once the link is lost (9 s); without one: never
  feel_q_schedule  the gradient scale at each q step is the profile's schedule at the filtered q"""
import argparse
import json
import math
import os
import sys
import threading

import yaml

import rospy
from std_msgs.msg import UInt64
from active_yoke.msg import FeelState, YokeState

YOKES = ['pilot', 'copilot']


def interp(points, q, key):
    if not points:
        return 1.0
    if q <= points[0]['q']:
        return points[0].get(key, 1.0)
    for a, b in zip(points, points[1:]):
        if q <= b['q']:
            w = (q - a['q']) / (b['q'] - a['q'])
            return a.get(key, 1.0) + w * (b.get(key, 1.0) - a.get(key, 1.0))
    return points[-1].get(key, 1.0)


def check(name, measured, expected, tol):
    ok = measured is not None and not (isinstance(measured, float) and math.isnan(measured)) and abs(measured - expected) <= tol
    return {'name': name, 'measured': measured, 'expected': expected, 'tolerance': tol, 'pass': bool(ok)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--scenario', required=True)
    ap.add_argument('--profile', required=True, help='a name under config/profiles')
    ap.add_argument('--end', type=float, required=True)
    ap.add_argument('--out', required=True)
    ap.add_argument('--name', default='')
    args = ap.parse_args(rospy.myargv()[1:])
    name = args.name or '%s_%s' % (args.scenario, args.profile)
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    with open(os.path.join(root, 'config', 'profiles', args.profile + '.yaml')) as f:
        prof = yaml.safe_load(f)
    os.makedirs(args.out, exist_ok=True)
    rospy.init_node('feel_scenario_recorder')
    lock = threading.Lock()
    hw = {y: [] for y in YOKES}
    fs = {y: [] for y in YOKES}
    last = {y: -1 for y in YOKES}
    done = threading.Event()
    ack = rospy.Publisher('~ack', UInt64, queue_size=100)

    def on_hw(y):
        def cb(m):
            with lock:
                if m.cycle <= last[y] and last[y] >= 0:
                    return
                last[y] = m.cycle
                t = m.header.stamp.to_sec()
                if t <= args.end and not done.is_set():
                    hw[y].append((t, m.theta_y, m.torque_measured))
                low = min(last.values())
                finished = all(r and r[-1][0] >= args.end - 1e-3 for r in hw.values())
            if low >= 0 and low % 20 == 0:
                ack.publish(UInt64(low))
            if finished:
                done.set()
        return cb

    def on_fs(y):
        def cb(m):
            with lock:
                if not done.is_set():
                    fs[y].append((m.header.stamp.to_sec(), m))
        return cb

    subs = [rospy.Subscriber('/%s/hw/state' % y, YokeState, on_hw(y), queue_size=100000, tcp_nodelay=True) for y in YOKES]
    subs += [rospy.Subscriber('/%s/controller/feel_state' % y, FeelState, on_fs(y), queue_size=10000) for y in YOKES]
    quiet, quiet_n = 0, 0
    while not done.wait(0.2):
        if rospy.is_shutdown():
            return
        with lock:
            n = sum(len(r) for r in hw.values())
        quiet = quiet + 1 if n == quiet_n else 0
        quiet_n = n
        if quiet >= 5:  # the clock went on before this node listened: acknowledge its cycle (feel_test_recorder.py)
            ack.publish(UInt64(int(round(rospy.get_rostime().to_sec() * 1000.0))))
    # The subscriptions stay (the callbacks keep acknowledging, so the clock runs on); the data is no longer appended.
    with lock:
        hw = {y: list(v) for y, v in hw.items()}
        fs = {y: list(v) for y, v in fs.items()}

    def theta(y, t):
        r = hw[y]
        i = min(len(r) - 1, max(0, int(round(t * 1000.0))))
        while i > 0 and r[i][0] > t + 1e-9:
            i -= 1
        return r[i][1]

    def state(y, t):
        best = None
        for stamp, m in fs[y]:
            if stamp <= t + 1e-9:
                best = m
        return best

    # The scenarios were written for the profiles they name: a yoke whose free response (time constant 2 Ja / D) has not
    # settled within the time a check allows cannot show that check; it is reported as not applicable, with why.
    force = prof.get('force', {}) or {}
    tau = 2.0 * float(prof['inertia']) / max(float(force.get('damping', 0.44)), 1e-3)
    na = []

    def settled_within(window, what):
        if 3.0 * tau <= window:  # within 5 % of settled
            return True
        na.append("%s: 3 x 2 Ja / D = %.1f s > %.1f s" % (what, 3.0 * tau, window))
        return False

    checks = {y: [] for y in YOKES}
    for y in YOKES:
        c = checks[y]
        if args.scenario == 'feel_trim':
            rate = prof.get('trim', {}).get('rate', 0.05)
            n3, n8 = state(y, 3.0).trim_neutral, state(y, 8.0).trim_neutral
            c.append(check('trim neutral moved 3-8 s [rad]', n8 - n3, min(5.0 * rate, prof.get('trim', {}).get('neutral_max', 0.5)), 0.1 * 5.0 * rate))
            if settled_within(2.0, 'yoke moved with the neutral (the 1 N.m pull from 1 s settled by 3 s)'):
                c.append(check('yoke moved with it 3-8.5 s [rad]', theta(y, 8.5) - theta(y, 3.0), n8 - n3, 0.2 * abs(n8 - n3) + 0.005))
            tr = prof.get('trim', {})
            at = min(max(theta(y, 11.9), tr.get('neutral_min', -0.5)), tr.get('neutral_max', 0.5))  # within the trim range
            c.append(check('after the release the neutral is at the yoke (within the trim range) [rad]',
                           state(y, 11.9).trim_neutral, at, 0.01))
            c.append(check('trim target 0 reached [rad]', state(y, 14.9).trim_neutral, 0.0, 1e-3))
        elif args.scenario == 'feel_autopilot':
            first = next((s for s, m in fs[y] if s > 9.0 and m.autopilot == 'overridden'), float('nan'))
            c.append(check('engaged at 4.9 s', int(state(y, 4.9).autopilot == 'engaged'), 1, 0))
            if settled_within(3.9, 'back-driven to the autopilot positions (3.9 s to settle)'):
                c.append(check('back-driven to +0.1 rad at 4.9 s [rad]', theta(y, 4.9), 0.1, 0.02))
                c.append(check('back-driven to -0.05 rad at 8.9 s [rad]', theta(y, 8.9), -0.05, 0.02))
            ot = prof.get('autopilot', {}).get('override_time', 0.3)
            c.append(check('overridden after the push, from 9 s [s]', first - 9.0, ot + 0.3, 0.3))
            c.append(check('latched at 11.9 s', int(state(y, 11.9).autopilot == 'overridden'), 1, 0))
            c.append(check('off at 12.9 s', int(state(y, 12.9).autopilot == 'off'), 1, 0))
            c.append(check('engaged again at 15.9 s', int(state(y, 15.9).autopilot == 'engaged'), 1, 0))
        elif args.scenario == 'feel_shaker':
            sh = prof.get('shaker', {})
            on = 1.0 if sh.get('enabled', False) and sh.get('phase', 'air') in ('air', 'any') else 0.0
            lvl = lambda a, b: max((m.shaker_level for s, m in fs[y] if a <= s < b), default=float('nan'))
            low = lambda a, b: min((m.shaker_level for s, m in fs[y] if a <= s < b), default=float('nan'))
            c.append(check('shaker level before the warning (0.5-4 s)', lvl(0.5, 4.0), 0.0, 1e-9))
            c.append(check('shaker level during the warning (4.5-7 s, min)', low(4.5, 7.0), on, 1e-6))
            c.append(check('shaker level after the warning (7.5-9 s)', lvl(7.5, 9.0), 0.0, 1e-9))
            c.append(check('link lost: stale at 9.8 s', int(state(y, 9.8).flight_stale), 1, 0))
            c.append(check('link lost: shaker level (9.5-end)', lvl(9.5, args.end), 0.0, 1e-9))
        elif args.scenario == 'feel_q_schedule':
            pts = (prof.get('schedule', {}) or {}).get('points', [])
            worst = 0.0
            for s, m in fs[y]:
                if s > 0.5:
                    worst = max(worst, abs(m.gradient_scale - interp(pts, m.dynamic_pressure, 'gradient_scale')))
            c.append(check('gradient scale = schedule(filtered q), worst [-]', worst, 0.0, 1e-3))
            c.append(check('gradient scale at 14.9 s (q 8000 Pa filtered) [-]', state(y, 14.9).gradient_scale,
                           interp(pts, state(y, 14.9).dynamic_pressure, 'gradient_scale'), 1e-3))
            c.append(check('filtered q at 14.9 s [Pa]', state(y, 14.9).dynamic_pressure, 8000.0, 80.0))
    report = {'scenario': args.scenario, 'profile': args.profile, 'checks': checks, 'not_applicable': sorted(set(na)),
              'pass': all(k['pass'] for y in YOKES for k in checks[y])}
    with open(os.path.join(args.out, name + '.json'), 'w') as f:
        json.dump(report, f, indent=1)
    for y in YOKES:
        for k in checks[y]:
            print('%s %s %s: %s: %s (expected %s +- %s)' % (name, y, 'PASS' if k['pass'] else 'FAIL', k['name'], k['measured'],
                                                    k['expected'], k['tolerance']))
    for n in sorted(set(na)):
        print('%s not applicable: %s' % (name, n))
    plot(name, args, hw, fs, report)


def plot(name, args, hw, fs, report):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    for y, style in zip(YOKES, ('-', '--')):
        r = hw[y][::5]
        t = [a[0] for a in r]
        ax[0].plot(t, [a[1] for a in r], style, label='%s yoke angle' % y)
        ax[1].plot(t, [a[2] for a in r], style, linewidth=0.6, label='%s C_mes' % y)
        f = fs[y]
        ft = [s for s, m in f]
        ax[0].plot(ft, [m.neutral for s, m in f], style, linewidth=0.8, label='%s neutral in force' % y)
        ax[2].plot(ft, [m.gradient_scale for s, m in f], style, label='%s gradient scale' % y)
        ax[2].plot(ft, [m.shaker_level for s, m in f], style, label='%s shaker level' % y)
        ax[2].plot(ft, [m.autopilot_weight for s, m in f], style, label='%s autopilot weight' % y)
        ax[3].plot(ft, [m.dynamic_pressure for s, m in f], style, label='%s filtered q' % y)
        ap = {'off': 0, 'engaged': 1, 'overridden': 2}
        ax[3].plot(ft, [1000.0 * ap.get(m.autopilot, -1) for s, m in f], style, linewidth=0.8,
                   label='%s autopilot x 1000 (0 off, 1 engaged, 2 overridden)' % y)
    ax[0].set_ylabel('[rad]')
    ax[1].set_ylabel('[N.m]')
    ax[2].set_ylabel('[-]')
    ax[3].set_ylabel('[Pa]')
    ax[3].set_xlabel('time [s] (lockstep)')
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(loc='upper left', fontsize=7)
    fig.suptitle('%s on both yokes, profile %s (%s)' % (args.scenario, args.profile, 'PASS' if report['pass'] else 'FAIL'))
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, name + '.png'), dpi=100)


if __name__ == '__main__':
    main()
