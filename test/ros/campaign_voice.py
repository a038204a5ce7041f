#!/usr/bin/env python3
"""A stand-in for the yoke's controller or monitor in the fault campaign (test/ros/campaign_chain.cpp).

Started by the campaign test under the real node's name (`__name:=controller __ns:=/pilot`) once the real nodelet
is unloaded, so the publisher and the sender hash are the ones the hardware accepts: what it says is then judged
by the checks behind the identity check, which is the point (a controller gone wrong, a monitor of another run).
It is silent until SIGUSR1 (the test sends it once the real nodelet is unloaded, so the two never speak for the
same cycle), then answers every hw/state of cycle k:
  --role controller --mode nan         hw/command for k with a NaN torque, for --nan-cycles states; then the last
                                       finite torque the real controller sent (seen on hw/command before), held
  --role monitor    --mode future      "not tripped" for cycle k + 1000, a cycle the hardware has not produced
  --role monitor    --mode other_run   "not tripped" for cycle k, but on another run_id than the state's
"""
import argparse
import math
import signal
import sys
import threading
import time

import rospy
from active_yoke.msg import MotorCommand, SafetyVerdict, YokeState


def sender_id(name):
    """core/safety/sender_identity.h: FNV-1a, 32 bit, of the resolved name."""
    h = 2166136261
    for c in name.encode():
        h ^= c
        h = (h * 16777619) & 0xFFFFFFFF
    return h


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--role", choices=("controller", "monitor"), required=True)
    ap.add_argument("--mode", choices=("nan", "future", "other_run"), required=True)
    ap.add_argument("--nan-cycles", type=int, default=30)
    args = ap.parse_args(rospy.myargv()[1:])
    rospy.init_node(args.role)
    me = rospy.get_name()
    sender = sender_id(me)
    judged = [0]
    live = [False]
    signal.signal(signal.SIGUSR1, lambda *_: live.__setitem__(0, True))
    if args.role == "controller":
        pub = rospy.Publisher("hw/command", MotorCommand, queue_size=16, tcp_nodelay=True)
        last_finite = [0.0]

        def on_command(c):
            if not live[0] and c.sender == sender and math.isfinite(c.torque):
                last_finite[0] = c.torque

        rospy.Subscriber("hw/command", MotorCommand, on_command, queue_size=16, tcp_nodelay=True)

        def on_state(s):
            if not live[0]:
                return
            judged[0] += 1
            torque = float("nan") if judged[0] <= args.nan_cycles else last_finite[0]
            try:
                pub.publish(MotorCommand(header=s.header, cycle=s.cycle, torque=torque, sender=sender))
            except rospy.ROSException:  # shutting down
                pass
    else:
        pub = rospy.Publisher("safety/verdict", SafetyVerdict, queue_size=16, tcp_nodelay=True)

        def on_state(s):
            if not live[0]:
                return
            judged[0] += 1
            v = SafetyVerdict(header=s.header, cycle=s.cycle, samples_judged=judged[0], tripped=False, reason=0,
                              trip_cycle=0, sender=sender, run_id=s.run_id, monitor_run=0x5EED, resets=0)
            if args.mode == "future":
                v.cycle = s.cycle + 1000
            else:
                v.run_id = (s.run_id ^ 0x5A5A5A5A) or 1
            try:
                pub.publish(v)
            except rospy.ROSException:  # shutting down
                pass

    rospy.Subscriber("hw/state", YokeState, on_state, queue_size=16, tcp_nodelay=True)

    def report_connections():  # the test waits until every subscriber of its topic is connected
        while not rospy.is_shutdown():
            rospy.set_param("~campaign_connections", pub.get_num_connections())
            time.sleep(0.1)

    threading.Thread(target=report_connections, daemon=True).start()
    rospy.loginfo("%s: stand-in %s (%s), sender 0x%08x", me, args.role, args.mode, sender)
    rospy.spin()
    return 0


if __name__ == "__main__":
    sys.exit(main())
