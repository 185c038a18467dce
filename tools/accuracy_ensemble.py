#!/usr/bin/python3
"""Accuracy against wall time over several starts: each SCAN is one accuracy sweep (a scan of the same settings,
e.g. cases/scans/accuracy_*.toml, or the windows tools/accuracy_windows.sh runs) of the same scene and rate,
started from a different configuration (particles.seed, or another parent state). Where single runs decorrelate
within a strain unit, the scatter between starts is the honest error of a difference.

    tools/accuracy_ensemble.py [--png FILE] [--reference KEY=VALUE ...] SCAN [SCAN ...]

SCAN is a scan's output directory or its scan.csv. Settings are matched between scans by their point names; the
reference is each scan's first point, or the one given with --reference as for tools/accuracy_table.py. For every
setting: η_r averaged over the starts where it and the reference both completed (± standard error over starts),
and its difference from the reference, taken start by start and then averaged (± standard error).
"""
import argparse
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from accuracy_table import completed, load, pareto_plot, seconds_per_strain  # noqa: E402


def mean_and_error(values):
    m = statistics.fmean(values)
    return m, (statistics.stdev(values) / math.sqrt(len(values)) if len(values) > 1 else float("nan"))


def eta(s):
    return s.summary["averages"]["eta_r/total"]["mean"]


def main(scans, png=None, reference=()):
    sweeps = [load(path, reference) for path in scans]
    refs = {ref.name for _, ref, _ in sweeps}
    if len(refs) > 1:
        sys.exit("the scans' references differ (" + ", ".join(sorted(refs)) + "); choose one with --reference")
    # Every setting once, in the order of the first scan that has it; labelled as there.
    order, label, explicit = [], {}, {}
    for settings, _, _ in sweeps:
        for s in settings:
            if s.name not in label:
                order.append(s.name)
                label[s.name], explicit[s.name] = s.label, s.explicit
    ref = refs.pop()
    print(f"{len(scans)} scans, reference {label[ref]}")
    if sweeps[0][2]:
        print("unless a label says otherwise: " + ", ".join(f"{k} = {v}" for k, v in sweeps[0][2].items()))
    print("\n| # | setting | starts | η_r (mean over starts) | difference from reference | s/strain | "
          "fixed-point passes per step |")
    print("|---|---|---|---|---|---|---|")
    points = []
    for name in [ref] + [n for n in order if n != ref]:
        # Only starts where both this setting and the reference completed: a difference is taken start by start.
        pairs = []
        for settings, r, _ in sweeps:
            s = next((s for s in settings if s.name == name), None)
            if s is not None and completed(s) and completed(r):
                pairs.append((s, r))
        if not pairs:
            continue
        etas = [eta(s) for s, _ in pairs]
        diffs = [(eta(s) - eta(r)) / eta(r) for s, r in pairs]
        seconds = statistics.fmean(seconds_per_strain(s) for s, _ in pairs)
        passes = statistics.fmean(s.summary.get("fixed_point_passes", 0) / max(s.summary["steps"], 1) for s, _ in pairs)
        eta_mean, eta_err = mean_and_error(etas)
        diff, diff_err = mean_and_error(diffs)
        kind = "reference" if name == ref else "explicit" if explicit[name] else "implicit"
        number = order.index(name) + 1
        points.append((number, label[name], diff, diff_err, seconds, kind))
        print(f"| {number} | {label[name]} | {len(pairs)} | {eta_mean:.4g} ± {eta_err:.2g} | {100 * diff:+.1f} ± "
              f"{100 * diff_err:.1f} % | {seconds:.1f} | {passes:.2f} |")
    if png:
        pareto_plot(points, png, f"error bars: standard error of the difference over {len(scans)} starts")
        print(f"\n{png}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scan", nargs="+", help="a scan's output directory or its scan.csv")
    parser.add_argument("--png", help="write the Pareto plot here")
    parser.add_argument("--reference", action="append", default=[], metavar="KEY=VALUE",
                        help="a varied key's value at the reference point, repeatable (default: the first point)")
    args = parser.parse_args()
    main(args.scan, args.png, args.reference)
