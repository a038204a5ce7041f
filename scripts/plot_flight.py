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
    tfs, ap_weight, ap_events, last_ap = [], [], [], None
    t0 = None
    with rosbag.Bag(a.bag) as bag:
        for topic, m, t in bag.read_messages(topics=["/pilot/hw/state", "/flightgear/attitude",
                                                     "/pilot/feel/flight_state", "/pilot/feel/autopilot",
                                                     "/pilot/controller/feel_state"]):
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
            elif topic == "/pilot/controller/feel_state":
                tfs.append(s)
                ap_weight.append(m.autopilot_weight)
                if m.autopilot != last_ap:
                    ap_events.append((s, m.autopilot))
                    last_ap = m.autopilot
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
    ax[0].legend(loc="upper left")
    if tfs:
        axw = ax[0].twinx()
        axw.plot(rel(tfs), ap_weight, color="C5", alpha=0.6, label="autopilot weight in the feel [-]")
        axw.set_ylim(-0.05, 1.05)
        axw.legend(loc="upper right")
        for te, what in ap_events:
            ax[0].axvline(te - t0, color="k", lw=0.6, ls=":")
            ax[0].annotate(what, (te - t0, ax[0].get_ylim()[1]), fontsize=7, rotation=90, va="top")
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
    fig.suptitle("The bench flying FlightGear's c172p: pitch doublets, the autopilot back-driving the yoke, an override")
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)
    print("samples: hw/state %d, attitude %d (%.1f Hz), flight_state %d" %
          (len(th), len(pitch), len(pitch) / max(1e-9, (tp[-1] - tp[0])) if len(tp) > 1 else 0.0, len(q)))
    if pitch:
        print("pitch: min %.2f deg, max %.2f deg" % (min(pitch), max(pitch)))
    if th:
        print("theta_y: min %.3f rad, max %.3f rad" % (min(th), max(th)))
    for te, what in ap_events:
        print("feel autopilot: %s at %.2f s" % (what, te - t0))
    if tap and ty:
        # How closely the back-driven yoke followed the autopilot's target (after the first second of engagement).
        import bisect
        errs = []
        for s_ap, pos in zip(tap, ap_pos):
            if s_ap - tap[0] < 1.0:
                continue
            i = bisect.bisect_left(ty, s_ap)
            if 0 <= i < len(ty):
                errs.append(abs(th[i] - pos))
        if errs:
            errs.sort()
            print("yoke - autopilot target while engaged: median %.4f rad, max %.4f rad over %d samples" %
                  (errs[len(errs) // 2], errs[-1], len(errs)))
    print("wrote", a.output)


if __name__ == "__main__":
    main()
