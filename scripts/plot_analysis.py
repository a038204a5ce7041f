#!/usr/bin/env python3
"""Draw the figures of the robustness analysis as PNG from `yoke_analysis ... --csv` outputs.

  scripts/plot_analysis.py bode FR.csv -o fig.png [--title T] [--band-tol 0.1] [--phase]
      Yoke admittance theta_y/C_p (paper Figs. 4 and 12) from `yoke_analysis freqresp --csv FR.csv`:
      open loop (dashed), minimal admittance (Yref = 0), maximal admittance (1/(Ja s^2)), closed loop with
      Yref, and Yref itself, in dB; the fidelity band |closed/Yref - 1| < band-tol is shaded.
  scripts/plot_analysis.py mu MU.csv [MU2.csv ...] -o fig.png [--label L ...] [--title T] [--w-max W]
      Real mu(omega) (paper Figs. 9, 13, 14) from `yoke_analysis margin --domain continuous --csv MU.csv`,
      one curve per file, the peak of each marked (margin = 1 / peak).

Run with the system python (/usr/bin/python3 has matplotlib on the bench PC).
"""
import argparse
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt  # noqa: E402

BODE_CURVES = [  # column prefix, label, style
    ("open_loop", "open loop (C_m = 0)", dict(color="tab:blue", linestyle="--")),
    ("minimal", "minimal admittance (Yref = 0)", dict(color="tab:green")),
    ("maximal", "maximal admittance (1/(Ja s^2))", dict(color="tab:red")),
    ("reference", "Yref", dict(color="black")),
    ("closed", "closed loop with Yref", dict(color="tab:purple", linewidth=2)),
]


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plot_analysis.py: {path}: no data rows")
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def require(data, path, columns):
    missing = [c for c in columns if c not in data]
    if missing:
        sys.exit(f"plot_analysis.py: {path}: missing column(s) {', '.join(missing)} "
                 f"(is it a yoke_analysis {'freqresp' if 'closed_mag' in columns else 'margin'} --csv file?)")


def db(values):
    return [20.0 * math.log10(v) if v > 0 else float("nan") for v in values]


def band_edge(data, tol):
    """Largest grid omega such that every grid point up to it has fidelity error < tol (0 if none)."""
    edge = 0.0
    for w, e in zip(data["omega_rad_s"], data["fidelity_error"]):
        if e >= tol:
            break
        edge = w
    return edge


def plot_bode(args):
    data = read_csv(args.csv[0])
    require(data, args.csv[0], ["omega_rad_s", "fidelity_error"] + [c + "_mag" for c, _, _ in BODE_CURVES])
    w = data["omega_rad_s"]
    panels = 2 if args.phase else 1
    fig, axes = plt.subplots(panels, 1, figsize=(8, 5 if panels == 1 else 7), sharex=True, squeeze=False)
    ax = axes[0][0]
    for col, label, style in BODE_CURVES:
        ax.semilogx(w, db(data[col + "_mag"]), label=label, **style)
    edge = band_edge(data, args.band_tol)
    if edge > w[0]:
        ax.axvspan(w[0], edge, color="tab:purple", alpha=0.08,
                   label=f"|closed/Yref - 1| < {args.band_tol:g} up to {edge:.3g} rad/s")
    ax.set_ylabel("|theta_y / C_p| [dB rad/N.m]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    if args.title:
        ax.set_title(args.title)
    if args.phase:
        axp = axes[1][0]
        for col, label, style in BODE_CURVES:
            axp.semilogx(w, data[col + "_phase_deg"], **style)
        axp.set_ylabel("phase [deg]")
        axp.grid(True, which="both", alpha=0.3)
    axes[-1][0].set_xlabel("omega [rad/s]")
    fig.tight_layout()
    fig.savefig(args.output, dpi=args.dpi)


def plot_mu(args):
    labels = args.label or []
    if labels and len(labels) != len(args.csv):
        sys.exit(f"plot_analysis.py: --label given {len(labels)} times for {len(args.csv)} CSV files")
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for i, path in enumerate(args.csv):
        data = read_csv(path)
        require(data, path, ["omega_rad_s", "mu"])
        pts = [(w, m) for w, m in zip(data["omega_rad_s"], data["mu"]) if not args.w_max or w <= args.w_max]
        w = [p[0] for p in pts]
        mu = [p[1] for p in pts]
        label = labels[i] if labels else path
        line, = ax.semilogx(w, mu, label=label)
        k = max(range(len(mu)), key=lambda j: mu[j])
        if mu[k] > 0:
            ax.plot([w[k]], [mu[k]], "*", color=line.get_color(), markersize=10)
            ax.annotate(f"{mu[k]:.3g} at {w[k]:.4g} rad/s", (w[k], mu[k]), textcoords="offset points",
                        xytext=(6, 4), fontsize=8, color=line.get_color())
    ax.axhline(1.0, color="gray", linewidth=0.8, linestyle=":")
    ax.set_xlabel("omega [rad/s]")
    ax.set_ylabel("real mu (dJp, dJa) [-]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    if args.title:
        ax.set_title(args.title)
    fig.tight_layout()
    fig.savefig(args.output, dpi=args.dpi)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("kind", choices=["bode", "mu"], help="figure kind")
    p.add_argument("csv", nargs="+", help="yoke_analysis --csv output(s)")
    p.add_argument("-o", "--output", required=True, help="PNG file to write")
    p.add_argument("--title", default="")
    p.add_argument("--label", action="append", help="mu: one legend label per CSV, in order")
    p.add_argument("--band-tol", type=float, default=0.1, help="bode: fidelity tolerance [-]")
    p.add_argument("--phase", action="store_true", help="bode: add a phase panel")
    p.add_argument("--w-max", type=float, default=0.0, help="mu: clip the plot above this omega [rad/s]")
    p.add_argument("--dpi", type=int, default=110)
    args = p.parse_args(argv)
    if args.kind == "bode":
        if len(args.csv) != 1:
            sys.exit("plot_analysis.py: bode takes exactly one CSV")
        plot_bode(args)
    else:
        plot_mu(args)


if __name__ == "__main__":
    main()
