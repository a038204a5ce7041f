#!/usr/bin/env python3
"""Plot a yoke_sim CSV log as stacked panels, in the style of the paper's Figs. 7 and 15.

  scripts/plot_csv.py run.csv -o run.png [--title T] [--peak-current A] [--continuous-current A]

Panels: theta_ref (dashed) and theta_y [rad]; torques C_mes, C_m and the pilot's intended torque [N.m];
motor current [A] with the drive limits as horizontal lines when given. Only the columns the file has are
drawn (the first seven, t..motor_current, are always written by yoke_sim).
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
    ap.add_argument("--peak-current", type=float, help="drive peak-current limit to draw [A]")
    ap.add_argument("--continuous-current", type=float, help="continuous-current limit to draw [A]")
    args = ap.parse_args(argv)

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
        for value, style, label in ((args.peak_current, "r--", "peak limit"),
                                    (args.continuous_current, "y--", "continuous limit")):
            if value is not None:
                ax.axhline(value, color=style[0], ls="--", lw=1.0, label=f"{label} {value:g} A")
                ax.axhline(-value, color=style[0], ls="--", lw=1.0)
        ax.set_ylabel("current [A]")
        ax.legend(loc="upper right")

    for ax in axes:
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
