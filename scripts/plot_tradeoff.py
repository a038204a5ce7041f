#!/usr/bin/env python3
"""The paper's performance/robustness trade-off, drawn: felt fidelity band against robustness.

  scripts/plot_tradeoff.py --tool BUILD/devel/lib/active_yoke/yoke_analysis [-o docs/figures/tradeoff.png]
                           [--json FILE] [--compensate-yoke on|off]

Every point is one controller evaluated by `yoke_analysis` itself, one run per number (so each point equals
`yoke_analysis margin` / `freqresp` / `ja-limit` run by hand on that controller):
  band      freqresp --Ja 0.1 --Da 0.44 --Ka 1 --domain discrete: the 10 % complex-ratio band of the felt admittance
  margin    margin --domain discrete at Ja0 = 1 and Ja0 = 0.1 (Jy = 0.03): robust margin in (dJp, dJa)
  Ja limit  ja-limit (the shipped pilot envelope of config/yoke.yaml, Dp in its range): Ja_min
The PD family sweeps (Kp, Kv) of eq. (2); the H-inf family is `synth --objective felt` with its error band
upper end swept (the knob that trades fidelity for robustness). The paper's PD and the shipped designs are marked.
Run with the system python (/usr/bin/python3 has matplotlib).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PD_KP = [75.0, 150.0, 300.0, 600.0]
PD_KV = [2.4, 4.8, 9.6]
HINF_BANDS = [10.0, 20.0, 30.0, 50.0]
FELT_SYNTH = ["--margin-target", "0.5", "--ja-limit-target", "0.06", "--starts", "4", "--seed", "1"]


def run(tool, *args):
    cmd = [tool] + [str(a) for a in args] + ["--json"]
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"plot_tradeoff.py: {' '.join(cmd)} failed:\n{p.stderr}")
    return json.loads(p.stdout)


def evaluate(tool, controller, comp):
    c = ["--controller", controller, "--compensate-yoke", comp]
    fr = run(tool, "freqresp", *c, "--Ja", 0.1, "--Da", 0.44, "--Ka", 1, "--w-min", 0.1, "--w-max", 3000,
             "--points", 600, "--domain", "discrete")
    m1 = run(tool, "margin", *c, "--Ja0", 1.0, "--Jy", 0.03, "--domain", "discrete")
    m01 = run(tool, "margin", *c, "--Ja0", 0.1, "--Jy", 0.03, "--domain", "discrete")
    ja = run(tool, "ja-limit", *c, "--Dp-min", 0, "--Dp-max", 10)
    def margin(m):
        return (m["margin"] if m["margin"] is not None else 1.0) if m["nominal_stable"] else 0.0
    return dict(band=fr["band_ratio_rad_s"], band_db=fr["band_db_rad_s"], stable=fr["loop_stable"],
                margin_1=margin(m1), margin_01=margin(m01), ja_min=ja["Ja_min"], ja_found=ja["found"],
                Ja_kind=fr["Ja_kind"])


def pd_yaml(path, kp, kv):
    with open(path, "w") as f:
        f.write(f"type: pd\nname: pd_{kp:g}_{kv:g}\ndescription: \"PD sweep Kp {kp:g} Kv {kv:g}\"\n"
                f"pd:\n  Kp: {kp}\n  Kv: {kv}\n  tau_v: 0.001\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tool", required=True)
    ap.add_argument("-o", "--out", default=os.path.join(ROOT, "docs/figures/tradeoff.png"))
    ap.add_argument("--json")
    ap.add_argument("--compensate-yoke", default="on", choices=["on", "off"])
    args = ap.parse_args()
    tool = os.path.abspath(args.tool)
    pts = []
    with tempfile.TemporaryDirectory() as tmp:
        for kp in PD_KP:
            for kv in PD_KV:
                y = os.path.join(tmp, f"pd_{kp:g}_{kv:g}.yaml")
                pd_yaml(y, kp, kv)
                pts.append(dict(family="PD", label=f"Kp {kp:g}, Kv {kv:g}", Kp=kp, Kv=kv,
                                paper=(kp == 150.0 and kv == 4.8), **evaluate(tool, y, args.compensate_yoke)))
        for b in HINF_BANDS:
            y = os.path.join(tmp, f"hinf_felt_{b:g}.yaml")
            s = run(tool, "synth", "--objective", "felt", "--compensate-yoke", args.compensate_yoke,
                    "--band-max", b, *FELT_SYNTH, "--out", y)
            pts.append(dict(family="H-inf (felt synth)", label=f"band-max {b:g}", band_max=b,
                            claims_met=s["claims"]["all_met"], **evaluate(tool, y, args.compensate_yoke)))
        for name in ["hinf", "hinf_felt"]:
            y = os.path.join(ROOT, "config/controllers", name + ".yaml")
            if os.path.exists(y):
                pts.append(dict(family="shipped", label=f"config/controllers/{name}.yaml",
                                **evaluate(tool, y, args.compensate_yoke)))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(pts, f, indent=1)
    kind = pts[0]["Ja_kind"]
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    panels = [("margin_1", "discrete margin at Ja0 = 1 (higher is better)"),
              ("margin_01", "discrete margin at Ja0 = 0.1 (higher is better)"),
              ("ja_min", f"Ja_min, {kind} [kg.m^2] (lower is better)")]
    style = {"PD": dict(marker="o", color="tab:blue"), "H-inf (felt synth)": dict(marker="s", color="tab:red"),
             "shipped": dict(marker="*", color="black", s=140)}
    for ax, (key, title) in zip(axes, panels):
        for fam, st in style.items():
            xs = [p["band"] for p in pts if p["family"] == fam]
            ys = [p[key] for p in pts if p["family"] == fam]
            ax.scatter(xs, ys, label=fam, **st)
        for p in pts:
            if p.get("paper"):
                ax.scatter([p["band"]], [p[key]], s=220, facecolors="none", edgecolors="tab:green", linewidths=2,
                           label="paper's PD (Kp 150, Kv 4.8)")
            if p["family"] == "shipped":
                ax.annotate(os.path.basename(p["label"]), (p["band"], p[key]), fontsize=7,
                            textcoords="offset points", xytext=(4, 4))
        ax.set_xscale("log")
        ax.set_xlabel(f"felt 10 % band at Ja = 0.1 ({kind}) [rad/s]")
        ax.set_title(title, fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"Performance/robustness trade-off, sampled loop, yoke compensation {args.compensate_yoke}")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out} ({len(pts)} designs)")


if __name__ == "__main__":
    main()
