#!/usr/bin/python3
"""Flow curve of a scan: η_r against the shear rate on log-log axes, total and contributions, with error bars.

    tools/plot_flow_curve.py SCAN PNG [--x KEY|auto] [--total-only]

SCAN is the scan.csv that `stribeck scan` writes, or the scan's output directory. Its varied keys are the columns between "point" and
"status"; KEY (default flow.shear_rate) is the abscissa and every other varied key splits the points into one
line per value (one colour each); "auto" takes flow.shear_rate when the scan varies it, else its first numeric
varied key. Only completed points are drawn; non-positive values, which a log axis cannot show (a contact
contribution of 0 below the thickening), are left out.

--total-only draws η_r alone, on logarithmic axes only where the values are positive and span a decade: the
picture `stribeck scan` draws of every scan it finishes (scan.png beside the table). Without matplotlib the
script says so in one line and exits with code 3.
"""
import argparse
import itertools
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: E402
    from matplotlib.lines import Line2D  # noqa: E402
except ImportError:
    print(f"matplotlib is not installed for {sys.executable} (Debian: apt-get install python3-matplotlib)",
          file=sys.stderr)
    sys.exit(3)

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
    except (TypeError, ValueError):
        return float("nan")


def abscissa(varied, rows):
    """flow.shear_rate if varied, else the first varied key whose values are all numbers."""
    if "flow.shear_rate" in varied:
        return "flow.shear_rate"
    for key in varied:
        if key != "case" and rows and all(not math.isnan(number(r[key])) for r in rows):
            return key
    sys.exit(f"no numeric varied key to draw against (varied: {', '.join(varied) or 'none'})")


def spans_a_decade(values):
    values = [v for v in values if not math.isnan(v)]
    return bool(values) and min(values) > 0 and max(values) >= 10 * min(values)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("scan_csv")
    parser.add_argument("png")
    parser.add_argument("--x", default="flow.shear_rate", help="varied key on the abscissa, or auto")
    parser.add_argument("--total-only", action="store_true", help="η_r alone, axes logarithmic where they can be")
    args = parser.parse_args()

    _, varied, rows = read_scan(args.scan_csv)
    if args.x == "auto":
        args.x = abscissa(varied, rows)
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

    contributions = CONTRIBUTIONS[:1] if args.total_only else CONTRIBUTIONS
    fig, ax = plt.subplots(figsize=(7.2, 4.8))
    colours = itertools.cycle(plt.rcParams["axes.prop_cycle"].by_key()["color"])
    group_handles = []
    for label, members in sorted(groups.items()):
        members.sort(key=lambda r: number(r[args.x]))
        colour = next(colours)
        for stem, _, style, marker in contributions:
            pts = [(number(r[args.x]), number(r[stem + "/mean"]), number(r[stem + "/error"])) for r in members]
            pts = [p for p in pts if (p[0] > 0 and p[1] > 0) or (args.total_only and p[1] == p[1])]
            if not pts:
                continue
            x, y, e = zip(*pts)
            e = [v if v == v else 0.0 for v in e]  # NaN error: no bar
            ax.errorbar(x, y, yerr=e, color=colour, linestyle=style, marker=marker, markersize=4, capsize=2,
                        linewidth=1.2)
        name = ", ".join(f"{k.split('.')[-1]} = {v}" for k, v in zip(others, label))
        group_handles.append(Line2D([], [], color=colour, label=name))

    xs = [number(r[args.x]) for r in done]
    ys = [number(r["eta_r/total/mean"]) for r in done]
    ax.set_xscale("log" if not args.total_only or spans_a_decade(xs) else "linear")
    ax.set_yscale("log" if not args.total_only or spans_a_decade(ys) else "linear")
    ax.set_xlabel(r"$\hat{\gamma}$" if args.x == "flow.shear_rate" else args.x)
    ax.set_ylabel(r"$\eta_r$")
    styles = [Line2D([], [], color="black", linestyle=s, marker=m, markersize=4, label=n)
              for _, n, s, m in contributions]
    # Outside the axes: a flow curve spans the whole plot, wherever the legend would go.
    if not args.total_only:
        ax.add_artist(ax.legend(handles=styles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8,
                                frameon=False))
    if others:
        ax.legend(handles=group_handles, loc="lower left", bbox_to_anchor=(1.02, 0.0), fontsize=8, frameon=False)
    ax.grid(True, which="major", alpha=0.3)
    fig.savefig(args.png, dpi=150, bbox_inches="tight")


if __name__ == "__main__":
    main()
