#!/usr/bin/env python3
"""Plot a yoke_sim CSV log as stacked panels, in the style of the paper's Figs. 7 and 15.

  scripts/plot_csv.py run.csv -o run.png [--title T] [--config yoke.yaml] [--peak-current A]
                      [--continuous-current A]

Panels: theta_ref (dashed) and theta_y [rad]; torques C_mes, C_m and the pilot's intended torque [N.m];
motor current [A] with the monitor's current limits (and the torque clamp's current) as horizontal lines.
Limits not given on the command line are read from the yoke config (safety.peak_current,
safety.continuous_current, torque_limit / (plant.gear_ratio * motor_kt)); the config is --config, else the
config/yoke.yaml of the nearest package directory above the CSV, else the one above this script. When the
log has the `tripped` column, the monitor trip (first row with tripped = 1) is a vertical line on every
panel. Only the columns the file has are drawn (the first seven, t..motor_current, are always written by
yoke_sim).
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")  # headless: no display on the bench PC or in CI
import matplotlib.pyplot as plt  # noqa: E402

REQUIRED = ["t", "theta_y", "theta_ref"]
# TripReason codes (msg/SafetyState.msg REASON_*) as yoke_sim writes them in `monitor_reason`.
REASONS = {1: "peak_current", 2: "i2t", 3: "torque_overload", 4: "position_limit", 5: "velocity_limit",
           6: "stale_state", 7: "deadline_miss", 8: "instability", 9: "nonfinite", 10: "drive_fault"}


def find_yoke_config(csv_path):
    """config/yoke.yaml of the nearest directory above the CSV, else above this script; None if none."""
    for start in (os.path.dirname(os.path.abspath(csv_path)), os.path.dirname(os.path.abspath(__file__))):
        d = start
        while True:
            candidate = os.path.join(d, "config", "yoke.yaml")
            if os.path.isfile(candidate):
                return candidate
            parent = os.path.dirname(d)
            if parent == d:
                break
            d = parent
    return None


def read_current_limits(path):
    """(peak, continuous, clamp) currents [A] from a yoke config; entries it lacks are None."""
    import yaml  # only needed when limits come from a config

    with open(path) as f:
        cfg = yaml.safe_load(f) or {}
    safety = cfg.get("safety") or {}
    clamp = None
    try:
        clamp = float(cfg["torque_limit"]) / (float(cfg["plant"]["gear_ratio"]) * float(cfg["motor_kt"]))
    except (KeyError, TypeError, ValueError, ZeroDivisionError):
        pass
    get = lambda key: float(safety[key]) if key in safety else None  # noqa: E731
    return get("peak_current"), get("continuous_current"), clamp


def first_trip(c):
    """(t, reason name) of the first row with tripped = 1, or None."""
    for i, flag in enumerate(c.get("tripped", [])):
        if flag == 1.0:
            code = c.get("monitor_reason", [math.nan] * (i + 1))[i]
            name = REASONS.get(int(code), "unknown") if not math.isnan(code) else "unknown"
            return c["t"][i], name
    return None


def read_columns(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if reader.fieldnames is None:
            raise ValueError(f"{path}: empty file")
        missing = [c for c in REQUIRED if c not in reader.fieldnames]
        if missing:
            raise ValueError(f"{path}: missing column(s) {', '.join(missing)}; found {', '.join(reader.fieldnames)}")
        cols = {name: [] for name in reader.fieldnames}
        for row in reader:
            for name in reader.fieldnames:
                try:
                    cols[name].append(float(row[name]))
                except (TypeError, ValueError):
                    cols[name].append(math.nan)
    if not cols["t"]:
        raise ValueError(f"{path}: no data rows")
    return cols


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv", help="yoke_sim --csv output")
    ap.add_argument("-o", "--output", help="PNG to write (default: the CSV name with .png)")
    ap.add_argument("--title", help="figure title (default: the CSV file name)")
    ap.add_argument("--config", help="yoke config for the current limits (default: found above the CSV)")
    ap.add_argument("--peak-current", type=float, help="monitor peak-current limit to draw [A]")
    ap.add_argument("--continuous-current", type=float, help="continuous-current (I2t) limit to draw [A]")
    args = ap.parse_args(argv)

    clamp_current = None
    config = args.config or find_yoke_config(args.csv)
    if args.config and not os.path.isfile(args.config):
        print(f"plot_csv.py: --config {args.config}: no such file", file=sys.stderr)
        return 1
    if config:  # the clamp line always comes from the config
        try:
            peak, continuous, clamp_current = read_current_limits(config)
        except Exception as e:  # a broken config only costs the limit lines, unless it was asked for
            if args.config:
                print(f"plot_csv.py: {args.config}: {e}", file=sys.stderr)
                return 1
            peak = continuous = None
        if args.peak_current is None:
            args.peak_current = peak
        if args.continuous_current is None:
            args.continuous_current = continuous

    try:
        c = read_columns(args.csv)
    except (OSError, ValueError) as e:
        print(f"plot_csv.py: {e}", file=sys.stderr)
        return 1
    out = args.output or os.path.splitext(args.csv)[0] + ".png"
    title = args.title or os.path.splitext(os.path.basename(args.csv))[0]
    t = c["t"]

    has_current = "motor_current" in c
    n = 3 if has_current else 2
    fig, axes = plt.subplots(n, 1, sharex=True, figsize=(10, 2.6 * n + 0.6))

    ax = axes[0]
    ax.plot(t, c["theta_ref"], "b--", lw=1.2, label=r"$\theta_{ref}$")
    ax.plot(t, c["theta_y"], "k-", lw=1.0, label=r"$\theta_y$")
    ax.set_ylabel("angle [rad]")
    ax.legend(loc="upper right")

    ax = axes[1]
    for name, style, label in (("torque_measured", "g-", r"$C_{mes}$"), ("torque_command", "r-", r"$C_m$"),
                               ("pilot_torque", "m-", r"pilot $C_p$")):
        if name in c:
            ax.plot(t, c[name], style, lw=0.9, label=label)
    ax.set_ylabel("torque [N.m]")
    ax.legend(loc="upper right")

    if has_current:
        ax = axes[2]
        ax.plot(t, c["motor_current"], "k-", lw=0.9, label="motor current")
        for value, color, ls, label in ((clamp_current, "b", ":", "torque clamp"),
                                        (args.peak_current, "r", "--", "peak limit"),
                                        (args.continuous_current, "y", "--", "continuous limit")):
            if value is not None:
                ax.axhline(value, color=color, ls=ls, lw=1.0, label=f"{label} {value:g} A")
                ax.axhline(-value, color=color, ls=ls, lw=1.0)
        ax.set_ylabel("current [A]")
        ax.legend(loc="upper right")

    trip = first_trip(c)
    for i, ax in enumerate(axes):
        if trip is not None:
            ax.axvline(trip[0], color="r", lw=1.4, alpha=0.8,
                       label=f"monitor trip {trip[0]:.3f} s ({trip[1]})" if i == 0 else None)
        ax.grid(True, alpha=0.3)
    if trip is not None:
        axes[0].legend(loc="upper right")
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
