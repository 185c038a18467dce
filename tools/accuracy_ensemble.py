#!/usr/bin/python3
"""Accuracy against wall time over independent seeds: each DIR is one accuracy sweep (tools/accuracy_sweep.sh)
of the same scene and rate started from a different configuration (particles.seed). Where single runs
decorrelate within a strain unit, seed-to-seed scatter is the honest error of a difference.

    tools/accuracy_ensemble.py [--png FILE] DIR [DIR ...]

For every setting: η_r averaged over the seeds where it and the ref_* setting both completed (± standard
error over seeds), and its difference from ref_*, taken seed by seed and then averaged (± standard error).
"""
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from accuracy_table import load, pareto_plot  # noqa: E402


def mean_and_error(values):
    m = statistics.fmean(values)
    return m, (statistics.stdev(values) / math.sqrt(len(values)) if len(values) > 1 else float("nan"))


def main(dirs, png=None):
    sweeps = [load(d) for d in dirs]
    completed = [{k: v for k, v in s.items() if v["status"] == "completed"} for s in sweeps]
    labels = sorted(set.union(*(set(c) for c in completed)), key=lambda k: (not k.startswith("ref"), k))
    refs = [k for k in labels if k.startswith("ref")]
    if not refs:
        sys.exit("no ref_* setting completed")
    ref = refs[0]
    print(f"{len(dirs)} directories, reference {ref}\n")
    print("| setting | seeds | η_r (mean over seeds) | difference from reference | s/strain | fixed-point passes per step |")
    print("|---|---|---|---|---|---|")
    points = []
    for label in labels:
        # Only seeds where both this setting and the reference completed: a difference is taken seed by seed.
        runs = [c for c in completed if label in c and ref in c]
        if not runs:
            continue
        etas = [c[label]["averages"]["eta_r/total"]["mean"] for c in runs]
        diffs = [(c[label]["averages"]["eta_r/total"]["mean"] - c[ref]["averages"]["eta_r/total"]["mean"])
                 / c[ref]["averages"]["eta_r/total"]["mean"] for c in runs]
        seconds = statistics.fmean(c[label]["seconds"]["wall"] / c[label]["strain"] for c in runs)
        passes = statistics.fmean(c[label].get("fixed_point_passes", 0) / max(c[label]["steps"], 1) for c in runs)
        eta, eta_err = mean_and_error(etas)
        diff, diff_err = mean_and_error(diffs)
        points.append((label, diff, diff_err, seconds))
        print(f"| {label} | {len(runs)} | {eta:.4g} ± {eta_err:.2g} | {100 * diff:+.1f} ± {100 * diff_err:.1f} % | "
              f"{seconds:.1f} | {passes:.2f} |")
    if png:
        pareto_plot(points, png, f"error bars: standard error of the difference over {len(dirs)} starts")
        print(f"\n{png}")


if __name__ == "__main__":
    args = sys.argv[1:]
    png = None
    if len(args) >= 2 and args[0] == "--png":
        png, args = args[1], args[2:]
    if not args:
        sys.exit(__doc__)
    main(args, png)
