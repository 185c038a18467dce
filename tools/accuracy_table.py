#!/usr/bin/python3
"""Table (markdown) and Pareto plot of an accuracy sweep: OUT/<label>/summary.json, reference = ref_*.

    tools/accuracy_table.py OUT [PNG]

Two errors are given for each difference from the reference. "combined" treats the two runs as independent.
"paired" is the standard error of the difference of the two η_r(strain) series, sampled at the reference's
output strains: runs that start from the same configuration stay correlated for a while (nearly identical
for small steps), and then the difference is known far better than either mean.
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


def blocked_error(x):
    """Standard error of the mean of a correlated series by blocking (Flyvbjerg-Petersen), with the plateau
    rule of Lee, Needs & Towler (PRE 83, 066706), as engine/block_average does for the run's own averages."""
    import numpy as np
    x = np.asarray(x, dtype=float)
    n = len(x)
    if n < 2:
        return 0.0
    levels = []
    while len(x) >= 4:
        levels.append((n // len(x), math.sqrt(x.var() / (len(x) - 1))))
        x = 0.5 * (x[: len(x) // 2 * 2 : 2] + x[1 : len(x) // 2 * 2 : 2])
    first = levels[0][1]
    if first == 0:
        return 0.0
    for size, err in levels:
        if size ** 3 > 2 * n * (err / first) ** 4:
            return err
    return max(err for _, err in levels)


def eta_series(out, label):
    import h5py
    import numpy as np
    with h5py.File(os.path.join(out, label, "results.h5"), "r") as f:
        g = f["observables/eta_r/total"]
        return np.array(g["strain"]), np.array(g["value"])


def paired_error(out, ref_label, label, steady_from, ref_mean):
    import numpy as np
    try:
        s0, v0 = eta_series(out, ref_label)
        s, v = eta_series(out, label)
    except (OSError, KeyError):
        return None
    keep = (s0 >= steady_from) & (s0 <= s[-1])
    if keep.sum() < 8:
        return None
    return blocked_error(np.interp(s0[keep], s, v) - v0[keep]) / ref_mean


def main(out, png=None):
    runs = load(out)
    refs = [k for k in runs if k.startswith("ref")]
    if not refs:
        sys.exit(f"{out}: no ref_* run")
    ref = runs[refs[0]]["averages"]["eta_r/total"]
    print(f"reference {refs[0]}: eta_r = {ref['mean']:.4g} ± {ref['error']:.2g}\n")
    print("| setting | status | η_r | difference from reference | combined error | paired error | steps/strain | s/strain | Newton it. | fixed-point passes |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    points = []
    for label in sorted(runs, key=lambda k: (not k.startswith("ref"), k)):
        d = runs[label]
        strain = max(d["strain"], 1e-300)
        seconds = d["seconds"]["wall"] / strain
        if d["status"] != "completed" or "eta_r/total" not in d["averages"]:
            print(f"| {label} | {d['status']}: {d.get('message', '')[:60]} | – | – | – | – | – | – | – | – |")
            continue
        e = d["averages"]["eta_r/total"]
        diff = (e["mean"] - ref["mean"]) / ref["mean"]
        err = math.hypot(e["error"], ref["error"]) / ref["mean"]
        paired = paired_error(out, refs[0], label, runs[refs[0]]["steady_from"], ref["mean"])
        paired_text = "–" if paired is None else f"{100 * paired:.1f} %"
        points.append((label, diff, paired if paired is not None else err, seconds))
        print(f"| {label} | completed | {e['mean']:.4g} ± {e['error']:.2g} | {100 * diff:+.1f} % | {100 * err:.1f} % | {paired_text} | "
              f"{d['steps_per_unit_strain']:.0f} | {seconds:.1f} | {d.get('newton_iterations', 0)} | "
              f"{d.get('fixed_point_passes', 0)} |")
    if png:
        pareto_plot(points, png, "error bars: paired error (combined where unpaired); red: explicit scheme")
        print(f"\n{png}")


def pareto_plot(points, png, title):
    """Signed error against wall seconds per strain: points are (label, difference, error, seconds)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.axhspan(-3, 3, color="0.9", label="±3 % of the reference")
    for label, diff, error, seconds in points:
        colour = "C3" if label.startswith("explicit") else ("k" if label.startswith("ref") else "C0")
        ax.errorbar(seconds, 100 * diff, yerr=100 * error, fmt="o", color=colour, capsize=2)
        ax.annotate(label, (seconds, 100 * diff), fontsize=7, xytext=(3, 3), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_xlabel("wall seconds per unit strain")
    ax.set_ylabel(r"$(\eta_r - \eta_r^{ref}) / \eta_r^{ref}$  [%]")
    ax.set_title(title, fontsize=8)
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(png, dpi=120)


if __name__ == "__main__":
    main(*sys.argv[1:])
