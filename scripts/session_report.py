#!/usr/bin/env python3
"""Session report of a recorded bench session (rosbag of the active_yoke suite).

Reads the bag with Debian's rosbag Python API and writes, into the output directory:
  positions.png  theta_ref (dashed) and theta_y per yoke, as in the paper's Figs. 7 and 15
  torques.png    measured torque C_mes, commanded motor torque, coupling torque per yoke
  current.png    motor current per yoke against the monitor's peak and continuous limits
  safety.png     monitor trips, I2t fraction and oscillation level per yoke, coupling flags
  summary.txt    cycles, gaps, peaks, trips with their reasons, coupling events
Usage: session_report.py SESSION.bag [-o DIR] [--config config/yoke.yaml]
"""
import argparse
import math
import os
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import rosbag  # noqa: E402
import yaml  # noqa: E402

YOKES = ("pilot", "copilot")
REASONS = {0: "none", 1: "peak current", 2: "I2t", 3: "torque overload", 4: "position limit",
           5: "velocity limit", 6: "stale state", 7: "deadline miss", 8: "instability",
           9: "non-finite", 10: "drive fault", 11: "sensor fault"}


def read_bag(path):
    data = {y: {"hw": [], "ctrl": [], "safety": [], "cpl": [], "config": {}} for y in YOKES}
    coupling = []
    topics = {}
    for y in YOKES:
        topics[f"/{y}/hw/state"] = (y, "hw")
        topics[f"/{y}/controller/state"] = (y, "ctrl")
        topics[f"/{y}/safety/state"] = (y, "safety")
        topics[f"/{y}/coupling/torque"] = (y, "cpl")
        # The configuration each yoke ran with (latched std_msgs/String YAML documents, once per node).
        topics[f"/{y}/hw/configuration"] = (y, "config")
        topics[f"/{y}/controller/configuration"] = (y, "config")
    with rosbag.Bag(str(path)) as bag:
        for topic, msg, _ in bag.read_messages(topics=list(topics) + ["/coupling/state"]):
            if topic == "/coupling/state":
                coupling.append(msg)
            elif topics[topic][1] == "config":
                data[topics[topic][0]]["config"][topic.split("/")[2]] = msg.data
            else:
                yoke, kind = topics[topic]
                data[yoke][kind].append(msg)
    return data, coupling


def stamp(msg):
    return msg.header.stamp.to_sec()


def series(msgs, field):
    return [getattr(m, field) for m in msgs]


def limits_from_config(path):
    try:
        with open(path) as f:
            cfg = yaml.safe_load(f) or {}
    except OSError:
        return {}
    return cfg.get("safety", {}) or {}


def cycle_gaps(hw):
    cycles = [m.cycle for m in hw]
    gaps = [(a, b) for a, b in zip(cycles, cycles[1:]) if b != a + 1]
    return cycles, gaps


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bag")
    ap.add_argument("-o", "--out", default=None, help="output directory (default: BAG without .bag + _report)")
    here = pathlib.Path(__file__).resolve().parent.parent
    ap.add_argument("--config", default=str(here / "config" / "yoke.yaml"),
                    help="yoke config for the limits when the bag has no recorded /<yoke>/hw/configuration")
    args = ap.parse_args()

    out = pathlib.Path(args.out or os.path.splitext(args.bag)[0] + "_report")
    out.mkdir(parents=True, exist_ok=True)
    data, coupling = read_bag(args.bag)
    present = [y for y in YOKES if data[y]["hw"]]
    if not present:
        print(f"session_report: no /<yoke>/hw/state messages in {args.bag}", file=sys.stderr)
        return 1
    # The limits the session ran with (recorded), else --config.
    recorded = data[present[0]]["config"].get("hw")
    lim = ((yaml.safe_load(recorded) or {}).get("safety", {}) or {}) if recorded else limits_from_config(args.config)
    t0 = min(stamp(data[y]["hw"][0]) for y in present)

    # Figure 1: positions.
    fig, axes = plt.subplots(len(present), 1, figsize=(10, 3.2 * len(present)), sharex=True, squeeze=False)
    for ax, y in zip(axes[:, 0], present):
        hw, ctrl = data[y]["hw"], data[y]["ctrl"]
        ax.plot([stamp(m) - t0 for m in hw], series(hw, "theta_y"), "k", lw=1.0, label=r"$\theta_y$ (measured)")
        if ctrl:
            ax.plot([stamp(m) - t0 for m in ctrl], series(ctrl, "theta_ref"), "b--", lw=1.0, label=r"$\theta_{ref}$")
        ax.set_ylabel(f"{y} angle [rad]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right")
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle("Yoke angle and admittance reference (cf. paper Figs. 7 and 15)")
    fig.tight_layout()
    fig.savefig(out / "positions.png", dpi=110)
    plt.close(fig)

    # Figure 2: torques.
    fig, axes = plt.subplots(len(present), 1, figsize=(10, 3.2 * len(present)), sharex=True, squeeze=False)
    for ax, y in zip(axes[:, 0], present):
        hw, ctrl, cpl = data[y]["hw"], data[y]["ctrl"], data[y]["cpl"]
        ax.plot([stamp(m) - t0 for m in hw], series(hw, "torque_measured"), lw=0.9, label=r"$C_{mes}$")
        ax.plot([stamp(m) - t0 for m in hw], series(hw, "torque_applied"), lw=0.9, label="motor torque applied")
        if cpl and any(abs(v) > 0 for v in series(cpl, "torque")):
            ax.plot([stamp(m) - t0 for m in cpl], series(cpl, "torque"), lw=0.9, label="coupling torque")
        ax.set_ylabel(f"{y} torque [N.m]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right")
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle("Torques")
    fig.tight_layout()
    fig.savefig(out / "torques.png", dpi=110)
    plt.close(fig)

    # Figure 3: current against its limits.
    fig, axes = plt.subplots(len(present), 1, figsize=(10, 3.0 * len(present)), sharex=True, squeeze=False)
    for ax, y in zip(axes[:, 0], present):
        hw = data[y]["hw"]
        ax.plot([stamp(m) - t0 for m in hw], series(hw, "motor_current"), "C3", lw=0.9, label="motor current")
        for key, style, label in (("peak_current", "r--", "peak limit"), ("continuous_current", "m:", "continuous limit")):
            if key in lim:
                ax.axhline(lim[key], color=style[0], ls=style[1:], lw=1.0, label=label)
                ax.axhline(-lim[key], color=style[0], ls=style[1:], lw=1.0)
        ax.set_ylabel(f"{y} current [A]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right")
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle("Motor current against the monitor limits")
    fig.tight_layout()
    fig.savefig(out / "current.png", dpi=110)
    plt.close(fig)

    # Figure 4: safety.
    fig, axes = plt.subplots(len(present) + 1, 1, figsize=(10, 2.6 * (len(present) + 1)), sharex=True, squeeze=False)
    lines = []
    for ax, y in zip(axes[:, 0], present):
        saf = data[y]["safety"]
        if saf:
            ts = [stamp(m) - t0 for m in saf]
            ax.step(ts, series(saf, "i2t_fraction"), where="post", label="I2t fraction")
            ax.step(ts, series(saf, "oscillation_energy"), where="post", label="oscillation level")
            ax.step(ts, [1.0 if m.tripped else 0.0 for m in saf], "r", where="post", lw=1.5, label="tripped")
        ax.axhline(1.0, color="k", lw=0.5)
        ax.set_ylabel(f"{y} [-]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right")
    axc = axes[-1, 0]
    if coupling:
        ts = [stamp(m) - t0 for m in coupling]
        axc.step(ts, [float(m.dual_input) for m in coupling], where="post", label="dual input")
        axc.step(ts, [float(not m.link_healthy) for m in coupling], where="post", label="link lost")
        axc.step(ts, [m.mode for m in coupling], where="post", label="mode in force")
        axc.legend(loc="upper right")
    axc.set_ylabel("coupling")
    axc.set_xlabel("time [s]")
    fig.suptitle("Safety events")
    fig.tight_layout()
    fig.savefig(out / "safety.png", dpi=110)
    plt.close(fig)

    # Text summary.
    lines.append(f"Session report for {args.bag}")
    for y in present:
        hw, ctrl, saf = data[y]["hw"], data[y]["ctrl"], data[y]["safety"]
        cycles, gaps = cycle_gaps(hw)
        dur = stamp(hw[-1]) - stamp(hw[0])
        lines.append(f"\n[{y}]")
        lines.append(f"  hw/state: {len(hw)} messages, cycles {cycles[0]}..{cycles[-1]}, {dur:.3f} s, "
                     f"{len(gaps)} gaps in cycle" + (f" (first {gaps[0]})" if gaps else ""))
        finite = [m for m in hw if math.isfinite(m.theta_y)]
        if finite:
            lines.append(f"  peak |theta_y| = {max(abs(m.theta_y) for m in finite):.4f} rad")
            lines.append(f"  peak |motor current| = {max(abs(m.motor_current) for m in finite):.3f} A"
                         + (f" (peak limit {lim['peak_current']} A)" if "peak_current" in lim else ""))
        if ctrl:
            last = ctrl[-1]
            sat = sum(1 for m in ctrl if m.saturated)
            # Bags recorded before controller/state carried yoke_compensated read as uncompensated.
            kind = ("felt; the admittance model runs %g" % last.Ja_internal
                    if getattr(last, "yoke_compensated", False) else "the admittance model's, no yoke compensation")
            lines.append(f"  controller {last.controller}: Ja={last.Ja:g} kg.m^2 ({kind}), Da={last.Da:g} N.m.s/rad, "
                         f"Ka={last.Ka:g} N.m/rad; saturated in {sat} cycles")
        trips = [m for m in saf if m.tripped]
        if trips:
            first = trips[0]
            lines.append(f"  SAFETY TRIP at t = {stamp(first) - t0:.3f} s (cycle {first.cycle}): "
                         f"{REASONS.get(first.reason, first.reason)}: {first.detail}")
        else:
            lines.append("  no safety trip")
    if coupling:
        modes = sorted({m.mode for m in coupling})
        dual = sum(1 for a, b in zip(coupling, coupling[1:]) if b.dual_input and not a.dual_input)
        lost = sum(1 for a, b in zip(coupling, coupling[1:]) if (not b.link_healthy) and a.link_healthy)
        lines.append(f"\n[coupling] modes in force {modes}; dual-input events {dual}; link-loss events {lost}")
        alerts = sorted({m.alert for m in coupling if m.alert})
        for a in alerts[:10]:
            lines.append(f"  alert: {a}")
    for y in present:
        for node, doc in sorted(data[y]["config"].items()):
            lines.append(f"\n[{y} {node} configuration in force]")
            lines.extend("  " + line for line in doc.splitlines())
    text = "\n".join(lines) + "\n"
    (out / "summary.txt").write_text(text)
    print(text, end="")
    print(f"figures: {', '.join(str(out / n) for n in ('positions.png', 'torques.png', 'current.png', 'safety.png'))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
