#!/usr/bin/env python3
"""Draw the control-feel test report of `yoke_feel_test --json OUT` as PNG figures (issue 20).

  scripts/plot_feel_test.py REPORT.json -o PREFIX
      PREFIX_sweep.png    force against position, measured over the reference, with the Part 60 force band
                          (+-max(10 %, 5 lbf x lever arm), as the JSON's force_at_*_travel tolerance)
      PREFIX_release.png  free release from 40 % of travel, both directions, measured over the reference, with the
                          +-5 % Ad residual band
      PREFIX_table.png    every test: measured, reference, tolerance, unit, PASS/FAIL

Run with the system python (/usr/bin/python3 has matplotlib).
"""
import argparse
import json
import sys

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt  # noqa: E402


def test(report, name):
    for t in report["tests"]:
        if t["name"] == name:
            return t
    return None


def where(report):
    """' (pilot yoke, rigid coupling)' for a report of a recorded yoke (launch/feel_test.launch), else ''."""
    if report.get("source") != "recording":
        return ""
    return f" ({report.get('yoke') or 'recorded'} yoke, {report.get('coupling', 'independent')} coupling, the suite)\n"


def sweep(report, out):
    c = report["curves"]
    fig, ax = plt.subplots(figsize=(8, 5.5))
    ref = c["sweep_reference"]
    tol = max((t["tolerance"] for t in report["tests"] if t["name"].startswith("static.force_at_")), default=0.0)
    ax.fill_between(ref["x"], [y - tol for y in ref["y"]], [y + tol for y in ref["y"]], color="0.85",
                    label=f"reference +- {tol:.3g} N.m (Part 60 force band)")
    ax.plot(ref["x"], ref["y"], color="black", linewidth=1, label="reference (ideal feel)")
    m = c["sweep_measured"]
    ax.plot(m["x"], m["y"], color="tab:red", linewidth=1.2, label="measured (bench, %s force)" % ("sensor" if report.get("force") == "sensor" else "rig"))
    # The moderate and rapid sweeps of the same path (dynamics in the force): measured dashed over their references.
    for tag, color in (("moderate", "tab:blue"), ("rapid", "tab:green")):
        if f"sweep_{tag}_measured" in c:
            ax.plot(c[f"sweep_{tag}_reference"]["x"], c[f"sweep_{tag}_reference"]["y"], color=color, linewidth=0.8,
                    alpha=0.6, label=f"{tag} sweep reference")
            ax.plot(c[f"sweep_{tag}_measured"]["x"], c[f"sweep_{tag}_measured"]["y"], color=color, linewidth=1,
                    linestyle="--", label=f"{tag} sweep measured")
    ax.set_xlabel("yoke position [rad]")
    ax.set_ylabel("force (torque) on the yoke [N.m]")
    ax.set_title(f"{report['profile']}{where(report)}: static sweep stop to stop, q = {report['q']:.0f} Pa "
                 f"({'PASS' if report['pass'] else 'FAIL'})")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def release(report, out):
    c = report["curves"]
    fig, axes = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    for ax, tag in zip(axes, ("positive", "negative")):
        ref, m = c.get(f"release_{tag}_reference"), c.get(f"release_{tag}_measured")
        if not ref:
            continue
        ad = ref["y"][0]
        ax.axhspan(-0.05 * abs(ad), 0.05 * abs(ad), color="0.9", label="+-5 % Ad")
        ax.plot(ref["x"], ref["y"], color="black", linewidth=1, label="reference (ideal feel)")
        ax.plot(m["x"], m["y"], color="tab:red", linewidth=1.2, label="measured")
        p0 = test(report, f"dynamic_{tag}.P0")
        verdict = "" if p0 is None else f", P0 {p0['measured']:.3g} s vs {p0['reference']:.3g} s"
        ax.set_title(f"free release, {tag} side{verdict}")
        ax.set_ylabel("yoke position [rad]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right")
    axes[-1].set_xlabel("time from release [s]")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def table(report, out):
    rows = []
    for t in report["tests"]:
        meas = "-" if t["measured"] is None else f"{t['measured']:.4g}"
        rows.append([t["name"], meas, f"{t['reference']:.4g}", f"+-{t['tolerance']:.3g}", t["unit"],
                     "PASS" if t["pass"] else "FAIL"])
    fig, ax = plt.subplots(figsize=(10, 0.32 * len(rows) + 1.2))
    ax.axis("off")
    tab = ax.table(cellText=rows, colLabels=["test", "measured", "reference", "tolerance", "unit", "result"],
                   loc="center", cellLoc="left")
    tab.auto_set_font_size(False)
    tab.set_fontsize(8)
    for i, t in enumerate(report["tests"], start=1):
        tab[i, 5].set_facecolor("#c8f0c8" if t["pass"] else "#f5c0c0")
    ax.set_title(f"{report['profile']}{where(report)}: control-feel tests, {'PASS' if report['pass'] else 'FAIL'}")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("report")
    ap.add_argument("-o", "--output", required=True, help="prefix of the PNG files")
    a = ap.parse_args()
    with open(a.report) as f:
        report = json.load(f)
    if "tests" not in report or "curves" not in report:
        sys.exit(f"{a.report}: not a yoke_feel_test report (no tests / curves)")
    if "sweep_reference" in report["curves"]:  # a plan without the static sweep (yoke_feel_test --tests) has none
        sweep(report, a.output + "_sweep.png")
    release(report, a.output + "_release.png")
    table(report, a.output + "_table.png")
    print(f"{a.output}_sweep.png, {a.output}_release.png, {a.output}_table.png")


if __name__ == "__main__":
    main()
