#!/usr/bin/env python3
"""The paper's performance/robustness trade-off, drawn: felt fidelity band against robustness.

  scripts/plot_tradeoff.py --tool BUILD/devel/lib/active_yoke/yoke_analysis [-o docs/figures/tradeoff.png]
                           [--json FILE] [--compensate-yoke on|off]

Every point comes from one `yoke_analysis tradeoff --json` run (the numbers are those `freqresp`, `margin` and
`ja-limit` give on that design; test_yoke_analysis checks the PD points one by one):
  band      the 10 % complex-ratio band of the felt admittance at Ja = 0.1, Da = 0.44, Ka = 1, sampled loop
  margin    discrete robust margin in (dJp, dJa) at Ja0 = 1 and Ja0 = 0.1 (Jy = 0.03)
  Ja limit  Ja_min over the pilot envelope of config/yoke.yaml
The PD family sweeps (Kp, Kv) of eq. (2); the H-inf family is the felt-objective synthesis with its error band's
upper end swept (the knob that trades fidelity for robustness). The paper's PD is circled, the shipped designs
starred; a synthesis whose claims the full tools do not confirm is hollow. A band of 0 (the felt response
misses Yref by 10 % already at 0.1 rad/s) has no place on the log axis and is listed in --json only.
Run with the system python (/usr/bin/python3 has matplotlib).
"""
import argparse
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PD_KP = [75, 150, 300, 600]
PD_KV = [2.4, 4.8, 9.6]
HINF_BANDS = [5, 10, 20, 30, 40]
# The felt synthesis's constraints: at least the paper PD's margin at Ja0 = 0.1 (0.524 compensated) and half its
# Ja limit (0.0836 / 2), the targets.
FELT_SYNTH = ["--margin-target", "0.53", "--ja-limit-target", "0.0405", "--starts", "4", "--seed", "1"]
SHIPPED = ["pd", "hinf", "hinf_mixsens"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tool", required=True)
    ap.add_argument("-o", "--out", default=os.path.join(ROOT, "docs/figures/tradeoff.png"))
    ap.add_argument("--json")
    ap.add_argument("--compensate-yoke", default="on", choices=["on", "off"])
    args = ap.parse_args()
    cmd = [os.path.abspath(args.tool), "tradeoff", "--compensate-yoke", args.compensate_yoke,
           "--kp", *map(str, PD_KP), "--kv", *map(str, PD_KV), "--hinf-band-max", *map(str, HINF_BANDS), *FELT_SYNTH]
    for name in SHIPPED:
        y = os.path.join("config/controllers", name + ".yaml")
        if os.path.exists(os.path.join(ROOT, y)):
            cmd += ["--design", y]
    p = subprocess.run(cmd + ["--json"], cwd=ROOT, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"plot_tradeoff.py: {' '.join(cmd)} failed:\n{p.stderr}")
    t = json.loads(p.stdout)
    pts = t["points"]
    for q in pts:
        for m in q["margins"]:
            # null margin: no destabilizing point with |d| < 0.999 (drawn at 1); unstable nominal loop: 0.
            q[f"margin_{m['Ja0']:g}"] = (m["margin"] if m["margin"] is not None else 1.0) if m["nominal_stable"] else 0.0
        q["paper"] = q["family"] == "PD" and q.get("Kp") == 150 and q.get("Kv") == 4.8
    if args.json:
        with open(args.json, "w") as f:
            json.dump(t, f, indent=1)
    kind = t["Ja_kind"]
    env = t["envelope"]
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.8))
    panels = [("margin_1", "discrete margin at Ja0 = 1 (higher is better)", False),
              ("margin_0.1", "discrete margin at Ja0 = 0.1 (higher is better)", False),
              ("Ja_min", f"Ja_min over the envelope Jp <= {env['Jp_max']:g}, Dp in [{env['Dp_min']:g}, "
                         f"{env['Dp_max']:g}] ({kind}) [kg.m^2] (lower is better)", True)]
    style = {"PD": dict(marker="o", color="tab:blue"), "H-inf (felt synth)": dict(marker="s", color="tab:red"),
             "shipped": dict(marker="*", color="black", s=160)}
    for ax, (key, title, logy) in zip(axes, panels):
        for fam, st in style.items():
            sel = [q for q in pts if q["family"] == fam and (not logy or q["ja_found"])]
            ok = [q for q in sel if q.get("synth_verified", True)]
            bad = [q for q in sel if not q.get("synth_verified", True)]
            ax.scatter([q["band_ratio_rad_s"] for q in ok], [q[key] for q in ok], label=fam, zorder=3, **st)
            if bad:  # a synthesis the full tools did not confirm: hollow
                ax.scatter([q["band_ratio_rad_s"] for q in bad], [q[key] for q in bad], marker=st["marker"],
                           facecolors="none", edgecolors=st["color"], zorder=3, label=fam + ", claims not met")
        for q in pts:
            if logy and not q["ja_found"]:
                continue
            if q["paper"]:
                ax.scatter([q["band_ratio_rad_s"]], [q[key]], s=260, facecolors="none", edgecolors="tab:green",
                           linewidths=2, label="paper's PD (Kp 150, Kv 4.8)", zorder=4)
            if q["family"] == "shipped":
                ax.annotate(os.path.basename(q["label"]).replace(".yaml", ""), (q["band_ratio_rad_s"], q[key]),
                            fontsize=7, textcoords="offset points", xytext=(5, 5))
            elif q["family"] == "PD":
                ax.annotate(f"{q['Kp']:g}/{q['Kv']:g}", (q["band_ratio_rad_s"], q[key]), fontsize=6, color="tab:blue",
                            textcoords="offset points", xytext=(3, -8))
            else:
                ax.annotate(f"{q['band_max']:g}", (q["band_ratio_rad_s"], q[key]), fontsize=6, color="tab:red",
                            textcoords="offset points", xytext=(3, -8))
        ax.set_xscale("log")
        if logy:
            ax.set_yscale("log")
        ax.set_xlabel(f"felt 10 % band at Ja = 0.1 ({kind}) [rad/s]")
        ax.set_title(title, fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"Performance/robustness trade-off, sampled loop, yoke compensation {args.compensate_yoke} "
                 "(PD labels Kp/Kv, H-inf labels the synthesis band upper end in rad/s)", fontsize=10)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out} ({len(pts)} designs)")


if __name__ == "__main__":
    main()
