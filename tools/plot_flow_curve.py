#!/usr/bin/python3
"""Flow curve of a scan: η_r against the shear rate on log-log axes, total and contributions, with error bars.

    tools/plot_flow_curve.py SCAN PNG [--x KEY]

SCAN is the scan.csv that `stribeck scan` writes, or the scan's output directory. Its varied keys are the columns between "point" and
"status"; KEY (default flow.shear_rate) is the abscissa and every other varied key splits the points into one
line per value (one colour each). Only completed points are drawn; non-positive values, which a log axis cannot
show (a contact contribution of 0 below the thickening), are left out.
"""
import argparse
import itertools
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from flow_curve_table import read_scan  # noqa: E402

CONTRIBUTIONS = [  # column stem, legend, line style, marker
    ("eta_r/total", "total", "-", "o"),
    ("eta_r/hydrodynamic", "hydrodynamic", "--", "s"),
    ("eta_r/contact", "contact", ":", "^"),
    ("eta_r/noncontact", "non-contact", "-.", "v"),
]


def number(text):
    try:
        return float(text)
    except ValueError:
        return float("nan")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("scan_csv")
    parser.add_argument("png")
    parser.add_argument("--x", default="flow.shear_rate", help="varied key on the abscissa")
    args = parser.parse_args()

    _, varied, rows = read_scan(args.scan_csv)
    if args.x not in varied:
        sys.exit(f"{args.scan_csv}: {args.x} is not a varied key; varied: {', '.join(varied) or 'none'}")
    done = [r for r in rows if r["status"] == "completed"]
    if len(done) < len(rows):
        print(f"{args.scan_csv}: {len(rows) - len(done)} of {len(rows)} points not completed, left out",
              file=sys.stderr)
    if not done:
        sys.exit(f"{args.scan_csv}: no completed point to plot")

    others = [k for k in varied if k != args.x]
    groups = {}
    for r in done:
        groups.setdefault(tuple(r[k] for k in others), []).append(r)

    fig, ax = plt.subplots(figsize=(7.2, 4.8))
    colours = itertools.cycle(plt.rcParams["axes.prop_cycle"].by_key()["color"])
    group_handles = []
    for label, members in sorted(groups.items()):
        members.sort(key=lambda r: number(r[args.x]))
        colour = next(colours)
        for stem, _, style, marker in CONTRIBUTIONS:
            pts = [(number(r[args.x]), number(r[stem + "/mean"]), number(r[stem + "/error"])) for r in members]
            pts = [p for p in pts if p[0] > 0 and p[1] > 0]
            if not pts:
                continue
            x, y, e = zip(*pts)
            e = [v if v == v else 0.0 for v in e]  # NaN error: no bar
            ax.errorbar(x, y, yerr=e, color=colour, linestyle=style, marker=marker, markersize=4, capsize=2,
                        linewidth=1.2)
        name = ", ".join(f"{k.split('.')[-1]} = {v}" for k, v in zip(others, label))
        group_handles.append(Line2D([], [], color=colour, label=name))

    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$\hat{\gamma}$" if args.x == "flow.shear_rate" else args.x)
    ax.set_ylabel(r"$\eta_r$")
    styles = [Line2D([], [], color="black", linestyle=s, marker=m, markersize=4, label=n)
              for _, n, s, m in CONTRIBUTIONS]
    # Outside the axes: a flow curve spans the whole plot, wherever the legend would go.
    ax.add_artist(ax.legend(handles=styles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, frameon=False))
    if others:
        ax.legend(handles=group_handles, loc="lower left", bbox_to_anchor=(1.02, 0.0), fontsize=8, frameon=False)
    ax.grid(True, which="major", alpha=0.3)
    fig.savefig(args.png, dpi=150, bbox_inches="tight")


if __name__ == "__main__":
    main()
