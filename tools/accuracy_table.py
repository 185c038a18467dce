#!/usr/bin/python3
"""Table (markdown) and Pareto plot of an accuracy sweep: OUT/<label>/summary.json, reference = ref_*.

    tools/accuracy_table.py OUT [PNG]
"""
import glob
import json
import math
import os
import sys


def load(out):
    runs = {}
    for path in glob.glob(os.path.join(out, "*", "summary.json")):
        with open(path) as f:
            runs[os.path.basename(os.path.dirname(path))] = json.load(f)
    return runs


def main(out, png=None):
    runs = load(out)
    refs = [k for k in runs if k.startswith("ref")]
    if not refs:
        sys.exit(f"{out}: no ref_* run")
    ref = runs[refs[0]]["averages"]["eta_r/total"]
    print(f"reference {refs[0]}: eta_r = {ref['mean']:.4g} ± {ref['error']:.2g}\n")
    print("| setting | status | η_r | difference from reference | combined error | steps/strain | s/strain | Newton it. | fixed-point passes |")
    print("|---|---|---|---|---|---|---|---|---|")
    points = []
    for label in sorted(runs, key=lambda k: (not k.startswith("ref"), k)):
        d = runs[label]
        strain = max(d["strain"], 1e-300)
        seconds = d["seconds"]["wall"] / strain
        if d["status"] != "completed" or "eta_r/total" not in d["averages"]:
            print(f"| {label} | {d['status']}: {d.get('message', '')[:60]} | – | – | – | – | – | – | – |")
            continue
        e = d["averages"]["eta_r/total"]
        diff = (e["mean"] - ref["mean"]) / ref["mean"]
        err = math.hypot(e["error"], ref["error"]) / ref["mean"]
        points.append((label, abs(diff), seconds))
        print(f"| {label} | completed | {e['mean']:.4g} ± {e['error']:.2g} | {100 * diff:+.1f} % | {100 * err:.1f} % | "
              f"{d['steps_per_unit_strain']:.0f} | {seconds:.1f} | {d.get('newton_iterations', 0)} | "
              f"{d.get('fixed_point_passes', 0)} |")
    if png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4))
        for label, diff, seconds in points:
            ax.scatter(seconds, max(diff, 1e-4), color="C3" if label.startswith("explicit") else "C0")
            ax.annotate(label, (seconds, max(diff, 1e-4)), fontsize=7)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall seconds per unit strain")
        ax.set_ylabel(r"$|\eta_r - \eta_r^{ref}| / \eta_r^{ref}$")
        fig.tight_layout()
        fig.savefig(png, dpi=120)
        print(f"\n{png}")


if __name__ == "__main__":
    main(*sys.argv[1:])
