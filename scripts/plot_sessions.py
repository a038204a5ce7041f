#!/usr/bin/env python3
"""The paper's Fig. 7 and Fig. 15 sessions, PD against the shipped H-inf, side by side (issue 12).

  scripts/plot_sessions.py [--build-dir build] [-o docs/figures/sessions_pd_vs_hinf.png] [--summary FILE]

Runs `yoke_sim` four times: each scenario (config/scenarios/fig7_clench_pd.yaml, fig15_pilot_session.yaml: the
same relaxed pilot, the same 1 N.m push, the same clench Jp 0.01 -> 0.05 kg.m^2, Kp 5 -> 100 N.m/rad, the same
1.5 Hz excitation; the clench at 7.5 s and 5 s) with `--controller config/controllers/pd.yaml` and with
`--controller config/controllers/hinf.yaml` (and the mixed-sensitivity hinf_mixsens.yaml), all at Ja = 0.1 kg.m^2 (Da 0.44, Ka 1), with the monitor in the
loop as on the bench. Yoke compensation as each scenario sets it: off in Fig. 7 (the paper's setting, Ja the
admittance model's), on in Fig. 15 (the shipped default, Ja felt). Columns: PD, H-inf shipped, H-inf
mixed sensitivity; rows: scenario; each
panel theta_ref and theta_y [rad] over the motor current [A] with the peak-current limit, the monitor's trip as a
vertical line. Prints each run's yoke_sim summary (or writes it to --summary).
"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import yaml  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIOS = [("fig7_clench_pd", "Fig. 7 scenario (compensation off: Ja of the admittance model)"),
             ("fig15_pilot_session", "Fig. 15 scenario (compensation on: Ja felt)")]
CONTROLLERS = [("pd", "PD (pd.yaml)"), ("hinf", "H-inf, shipped (hinf.yaml, felt objective)"),
               ("hinf_mixsens", "H-inf, mixed sensitivity (hinf_mixsens.yaml)")]
JA = 0.1  # [kg.m^2], the paper's performance objective


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in ("t", "theta_y", "theta_ref", "motor_current", "tripped")}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build-dir", default=os.path.join(ROOT, "build"))
    ap.add_argument("-o", "--output", default=os.path.join(ROOT, "docs", "figures", "sessions_pd_vs_hinf.png"))
    ap.add_argument("--summary", help="write the yoke_sim summaries here instead of printing them")
    args = ap.parse_args()
    tool = os.path.join(args.build_dir, "devel", "lib", "active_yoke", "yoke_sim")
    if not os.path.exists(tool):
        sys.exit(f"plot_sessions.py: no yoke_sim at {tool} (build it, or pass --build-dir)")
    with open(os.path.join(ROOT, "config", "yoke.yaml")) as f:
        peak = float(yaml.safe_load(f)["safety"]["peak_current"])

    fig, axes = plt.subplots(4, len(CONTROLLERS), figsize=(6 * len(CONTROLLERS), 10), sharex="row",
                             gridspec_kw=dict(height_ratios=[2, 1, 2, 1]))
    summaries = []
    with tempfile.TemporaryDirectory() as tmp:
        for i, (scen, scen_label) in enumerate(SCENARIOS):
            for j, (ctrl, ctrl_label) in enumerate(CONTROLLERS):
                out = os.path.join(tmp, f"{scen}_{ctrl}.csv")
                cmd = [tool, os.path.join("config", "scenarios", scen + ".yaml"), "--controller",
                       os.path.join("config", "controllers", ctrl + ".yaml"), "--Ja", str(JA), "--csv", out]
                p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
                if p.returncode not in (0, 2, 3) or not os.path.exists(out):
                    sys.exit(f"plot_sessions.py: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
                summaries.append("$ yoke_sim " + " ".join(cmd[1:-2]) + "\n" + p.stdout)
                d = read_csv(out)
                trip = next((t for t, x in zip(d["t"], d["tripped"]) if x > 0.5), None)
                ax, axc = axes[2 * i, j], axes[2 * i + 1, j]
                ax.plot(d["t"], d["theta_ref"], "--", lw=0.8, label="theta_ref")
                ax.plot(d["t"], d["theta_y"], lw=0.8, label="theta_y")
                ax.set_ylabel("[rad]")
                ax.set_title(f"{scen_label}\n{ctrl_label}, Ja = {JA:g}" +
                             (f": monitor trip at {trip:.3f} s" if trip is not None else ": no trip"), fontsize=9)
                axc.plot(d["t"], d["motor_current"], lw=0.6, color="tab:red")
                for s in (peak, -peak):
                    axc.axhline(s, color="k", lw=0.6, ls=":")
                axc.set_ylabel("current [A]")
                axc.set_xlabel("t [s]")
                for a in (ax, axc):
                    if trip is not None:
                        a.axvline(trip, color="k", lw=0.8)
                    a.grid(alpha=0.3)
                if i == 0 and j == 0:
                    ax.legend(fontsize=8, loc="upper left")
    fig.suptitle("Same pilot, same clench (Jp 0.01 -> 0.05 kg.m^2, Kp 5 -> 100 N.m/rad): PD against our H-inf designs "
                 f"H-inf at Ja = {JA:g} kg.m^2 (yoke_sim, monitor in the loop; dotted: peak-current limit)",
                 fontsize=10)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
    fig.savefig(args.output, dpi=110)
    text = "\n".join(summaries)
    if args.summary:
        with open(args.summary, "w") as f:
            f.write(text)
    else:
        print(text)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
