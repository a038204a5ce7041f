#!/usr/bin/env python3
"""Draw the identification report of `yoke_identify` (issue 19, docs/identification.md) as PNG.

  scripts/plot_identify.py DIR
      Reads DIR/frf_free.csv, DIR/frf_blocked.csv, DIR/validation_free.csv, DIR/validation_blocked.csv and
      DIR/plant.yaml; writes DIR/identify.png: per set-up and channel the measured response (magnitude with its
      95 % band, phase), the fitted model over it and the coherence; the held-out validation period measured
      against the model; the parameter table with the 95 % intervals and the verdict.

Run with the system python (/usr/bin/python3 has matplotlib on the bench PC).
"""
import argparse
import cmath
import csv
import math
import os
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt  # noqa: E402
import yaml  # noqa: E402

UNITS = {"theta_y": "rad/N.m", "theta_m": "rad/N.m", "c_mes": "N.m/N.m"}


def read_frf(path):
    channels = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            ch = channels.setdefault(row["channel"], {k: [] for k in ("w", "g", "s", "coh", "m")})
            ch["w"].append(float(row["omega"]))
            ch["g"].append(complex(float(row["re"]), float(row["im"])))
            ch["s"].append(float(row["sigma"]))
            ch["coh"].append(float(row["coherence"]))
            ch["m"].append(complex(float(row["model_re"]), float(row["model_im"])))
    return channels


def read_validation(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0].keys()} if rows else {}


def db(x):
    return 20.0 * math.log10(max(abs(x), 1e-300))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    args = ap.parse_args()
    d = args.dir
    setups = [("free", read_frf(os.path.join(d, "frf_free.csv")), read_validation(os.path.join(d, "validation_free.csv"))),
              ("blocked", read_frf(os.path.join(d, "frf_blocked.csv")),
               read_validation(os.path.join(d, "validation_blocked.csv")))]
    with open(os.path.join(d, "plant.yaml")) as f:
        plant = yaml.safe_load(f)

    n_rows = sum(len(s[1]) for s in setups)
    fig = plt.figure(figsize=(16, 3.0 * n_rows + 3))
    gs = fig.add_gridspec(n_rows + 1, 3, height_ratios=[3] * n_rows + [3])
    row = 0
    for name, frf, val in setups:
        for ch, data in frf.items():
            w = data["w"]
            ax = fig.add_subplot(gs[row, 0])
            mag = [db(g) for g in data["g"]]
            # sigma above |G| (a noise-dominated line): the band's floor is drawn 40 dB below the estimate
            lo = [max(db(max(abs(g) - 1.731 * s, 1e-300)), db(g) - 40.0) for g, s in zip(data["g"], data["s"])]
            hi = [db(abs(g) + 1.731 * s) for g, s in zip(data["g"], data["s"])]
            ax.fill_between(w, lo, hi, color="tab:blue", alpha=0.25, label="95 % band")
            ax.semilogx(w, mag, ".", color="tab:blue", label="measured")
            ax.semilogx(w, [db(m) for m in data["m"]], "-", color="tab:red", label="fitted eq. (1)")
            ax.set_ylabel("|%s / u| [dB %s]" % (ch, UNITS.get(ch, "")))
            ax.set_title("%s yoke: %s" % (name, ch))
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7)
            ax2 = fig.add_subplot(gs[row, 1])
            ax2.semilogx(w, [math.degrees(cmath.phase(g)) for g in data["g"]], ".", color="tab:blue")
            ax2.semilogx(w, [math.degrees(cmath.phase(m)) for m in data["m"]], "-", color="tab:red")
            ax2b = ax2.twinx()
            ax2b.semilogx(w, data["coh"], color="tab:green", alpha=0.6)
            ax2b.set_ylim(0, 1.05)
            ax2b.set_ylabel("coherence", color="tab:green")
            ax2.set_ylabel("phase [deg]")
            ax2.grid(True, which="both", alpha=0.3)
            ax3 = fig.add_subplot(gs[row, 2])
            if val and ch in val:
                ax3.plot(val["t"], val[ch], color="tab:blue", label="measured (held out)")
                ax3.plot(val["t"], val[ch + "_model"], color="tab:red", linestyle="--", label="model")
                ax3.set_xlabel("t [s] (one period, averaged)")
                ax3.legend(fontsize=7)
            ax3.grid(True, alpha=0.3)
            row += 1
    ax = fig.add_subplot(gs[n_rows, :])
    ax.axis("off")
    lines = ["%-18s %-12s 95 %% interval" % ("key", "identified")]
    for key, value in plant.get("plant", {}).items():
        iv = plant.get("intervals", {}).get(key, ["", ""])
        lines.append("%-18s %-12.6g [%.6g, %.6g]" % (key, value, iv[0], iv[1]))
    lines.append("")
    for i, line in enumerate(str(plant.get("verdict", "")).strip().split("\n")):
        lines.extend(textwrap.wrap(("verdict: " if i == 0 else "  ") + line, 180))
    ax.text(0.0, 1.0, "\n".join(lines), family="monospace", fontsize=8, va="top")
    fig.subplots_adjust(left=0.07, right=0.95, top=0.97, bottom=0.02, hspace=0.45, wspace=0.35)
    out = os.path.join(d, "identify.png")
    fig.savefig(out, dpi=80)
    print("wrote", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
