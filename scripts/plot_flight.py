#!/usr/bin/env python3
"""Plots a flight of the bench with FlightGear from its bag (scripts/fly_flightgear.sh): the pilot yoke's angle and
the elevator the bridge sent for it, the aircraft's pitch and FlightGear's dynamic pressure, and the autopilot's
target while it owned the pitch axis. Prints the figures docs/flightgear.md quotes."""
import argparse
import math

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import rosbag  # noqa: E402
import yaml  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("bag")
    ap.add_argument("-o", "--output", default="flight.png")
    ap.add_argument("--config", default=None, help="config/flightgear/<aircraft>.yaml (axis.travel, pull_sign)")
    a = ap.parse_args()
    travel, pull_sign = 0.35, 1.0
    if a.config:
        c = yaml.safe_load(open(a.config))["flightgear"]["axis"]
        travel, pull_sign = float(c["travel"]), float(c["pull_sign"])

    ty, th, tp, pitch, tq, q, tap, ap_pos = [], [], [], [], [], [], [], []
    t0 = None
    with rosbag.Bag(a.bag) as bag:
        for topic, m, t in bag.read_messages(topics=["/pilot/hw/state", "/flightgear/attitude",
                                                     "/pilot/feel/flight_state", "/pilot/feel/autopilot"]):
            s = m.header.stamp.to_sec()
            t0 = s if t0 is None else min(t0, s)
            if topic == "/pilot/hw/state":
                if m.cycle % 10 == 0:
                    ty.append(s)
                    th.append(m.theta_y)
            elif topic == "/flightgear/attitude":
                tp.append(s)
                pitch.append(math.degrees(m.vector.y))
            elif topic == "/pilot/feel/flight_state":
                tq.append(s)
                q.append(m.dynamic_pressure)
            elif m.engaged:
                tap.append(s)
                ap_pos.append(m.position)
    if t0 is None:
        raise SystemExit("no messages in " + a.bag)
    rel = lambda ts: [x - t0 for x in ts]  # noqa: E731
    elevator = [max(-1.0, min(1.0, -pull_sign * x / travel)) for x in th]

    fig, ax = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    ax[0].plot(rel(ty), th, label="pilot yoke theta_y [rad]")
    if tap:
        ax[0].plot(rel(tap), ap_pos, ".", ms=2, label="autopilot target [rad]")
    ax[0].set_ylabel("rad")
    ax[0].legend(loc="upper right")
    ax[1].plot(rel(ty), elevator, color="C2", label="elevator sent (-1 = nose up), trim aside")
    ax[1].set_ylabel("-")
    ax[1].legend(loc="upper right")
    ax[2].plot(rel(tp), pitch, color="C3", label="aircraft pitch [deg] (FlightGear)")
    ax2 = ax[2].twinx()
    ax2.plot(rel(tq), q, color="C4", alpha=0.5, label="q [Pa]")
    ax2.set_ylabel("q [Pa]")
    ax[2].set_ylabel("deg")
    ax[2].set_xlabel("time [s]")
    ax[2].legend(loc="upper left")
    ax2.legend(loc="upper right")
    fig.suptitle("The bench flying FlightGear's c172p: a pilot's pitch doublets through the yoke")
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)
    print("samples: hw/state %d, attitude %d (%.1f Hz), flight_state %d" %
          (len(th), len(pitch), len(pitch) / max(1e-9, (tp[-1] - tp[0])) if len(tp) > 1 else 0.0, len(q)))
    if pitch:
        print("pitch: min %.2f deg, max %.2f deg" % (min(pitch), max(pitch)))
    if th:
        print("theta_y: min %.3f rad, max %.3f rad" % (min(th), max(th)))
    print("wrote", a.output)


if __name__ == "__main__":
    main()
