#!/usr/bin/python3
"""Table (markdown) and Pareto plot of an accuracy sweep: a scan whose points are settings of one scene at one rate
(cases/scans/accuracy_*.toml), each compared with a reference point.

    tools/accuracy_table.py SCAN [PNG] [--reference KEY=VALUE ...]

SCAN is the scan's output directory or its scan.csv; each point's summary.json and results.h5 are read from its
directory beside it. The reference is the scan's first point, or the one point whose varied keys have the values
given with --reference (case=NAME for a scan's [[case]]). A setting is labelled by its case, if the scan has cases,
else by its value of the first varied key; and by every other varied key where it departs from that key's most
common value, which is printed above the table.

Two errors are given for each difference from the reference. "combined" treats the two runs as independent.
"paired" is the standard error of the difference of the two η_r(strain) series, sampled at the reference's
output strains: runs that start from the same configuration stay correlated for a while (nearly identical
for small steps), and then the difference is known far better than either mean.
"""
import argparse
import collections
import json
import math
import os
import sys
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from flow_curve_table import read_scan  # noqa: E402

Setting = collections.namedtuple("Setting", "number name label values status message summary directory explicit")


def short_names(keys):
    """Keys without their section, unless two would then look alike (as the scan's point names do)."""
    uses = collections.Counter(k.split(".", 1)[-1] for k in keys)
    return {k: k.split(".", 1)[-1] if uses[k.split(".", 1)[-1]] == 1 else k for k in keys}


def same_value(text, wanted):
    try:
        return float(text) == float(wanted)
    except ValueError:
        return text == wanted


def load(path, reference=()):
    """The sweep of one scan: (settings in scan order, the reference among them, the common values)."""
    directory, varied, rows = read_scan(path)
    if not rows:
        sys.exit(f"{path}: the scan has no points")
    # A varied column "case" (a scan's list of named settings) names each point; without one, a label is built
    # from the varied keys.
    shown = [k for k in varied if k != "case"]
    # Counter keeps first-seen order among equal counts, so a tie goes to the value the scan lists first.
    common = {k: collections.Counter(r[k] for r in rows).most_common(1)[0][0] for k in shown}
    short = short_names(shown)
    settings = []
    for number, r in enumerate(rows, 1):
        departures = [f"{short[k]}={r[k]}" for i, k in enumerate(shown)
                      if r[k] != common[k] or (i == 0 and "case" not in varied)]
        label = " ".join(([r["case"]] if "case" in varied else []) + departures)
        point = os.path.join(directory, r["point"])
        summary = scene = None
        try:
            with open(os.path.join(point, "summary.json")) as f:
                summary = json.load(f)
            with open(os.path.join(point, "scene.toml"), "rb") as f:
                scene = tomllib.load(f)
        except (OSError, ValueError):
            pass
        explicit = (scene or {}).get("time", {}).get("scheme", r.get("time.scheme")) == "explicit"
        settings.append(Setting(number, r["point"], label, {k: r[k] for k in varied}, r["status"], r.get("message", ""),
                                summary, point, explicit))
    wanted = [item.partition("=")[::2] for item in reference]
    for key, _ in wanted:
        if key not in varied:
            sys.exit(f"{path}: --reference {key}: not a varied key; varied: {', '.join(varied)}")
    matches = [s for s in settings if all(same_value(s.values[k], v) for k, v in wanted)] if wanted else settings[:1]
    if len(matches) != 1:
        sys.exit(f"{path}: --reference {' '.join(reference)} matches {len(matches)} points, not one")
    # The first varied key is in every label unless the case names the point.
    return settings, matches[0], {k: v for k, v in common.items() if "case" in varied or k != shown[0]}


def completed(s):
    return s.status == "completed" and s.summary is not None and "eta_r/total" in s.summary.get("averages", {})


def seconds_per_strain(s):
    return s.summary["seconds"]["wall"] / max(s.summary["strain"], 1e-300)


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


def eta_series(directory):
    import h5py
    import numpy as np
    with h5py.File(os.path.join(directory, "results.h5"), "r") as f:
        g = f["observables/eta_r/total"]
        return np.array(g["strain"]), np.array(g["value"])


def paired_error(ref, s, ref_mean):
    import numpy as np
    try:
        s0, v0 = eta_series(ref.directory)
        s1, v1 = eta_series(s.directory)
    except (OSError, KeyError):
        return None
    keep = (s0 >= ref.summary["steady_from"]) & (s0 <= s1[-1])
    if keep.sum() < 8:
        return None
    return blocked_error(np.interp(s0[keep], s1, v1) - v0[keep]) / ref_mean


def style(s, ref):
    return "reference" if s is ref else "explicit" if s.explicit else "implicit"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scan", help="the scan's output directory or its scan.csv")
    parser.add_argument("png", nargs="?", help="write the Pareto plot here")
    parser.add_argument("--reference", action="append", default=[], metavar="KEY=VALUE",
                        help="a varied key's value at the reference point, repeatable (default: the first point)")
    args = parser.parse_args()
    settings, ref, common = load(args.scan, args.reference)
    if not completed(ref):
        sys.exit(f"{args.scan}: the reference {ref.label} is {ref.status}")
    eta_ref = ref.summary["averages"]["eta_r/total"]
    print(f"reference {ref.label}: eta_r = {eta_ref['mean']:.4g} ± {eta_ref['error']:.2g}")
    if common:
        print("unless a label says otherwise: " + ", ".join(f"{k} = {v}" for k, v in common.items()))
    print("\n| # | setting | status | η_r | difference from reference | combined error | paired error | steps/strain | "
          "s/strain | Newton it. | fixed-point passes |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    points = []
    for s in [ref] + [s for s in settings if s is not ref]:
        if not completed(s):
            why = f"{s.status}: {s.message[:60]}" if s.message else s.status
            print(f"| {s.number} | {s.label} | {why} | – | – | – | – | – | – | – | – |")
            continue
        d = s.summary
        e = d["averages"]["eta_r/total"]
        diff = (e["mean"] - eta_ref["mean"]) / eta_ref["mean"]
        err = math.hypot(e["error"], eta_ref["error"]) / eta_ref["mean"]
        paired = paired_error(ref, s, eta_ref["mean"])
        paired_text = "–" if paired is None else f"{100 * paired:.1f} %"
        seconds = seconds_per_strain(s)
        points.append((s.number, s.label, diff, paired if paired is not None else err, seconds, style(s, ref)))
        print(f"| {s.number} | {s.label} | completed | {e['mean']:.4g} ± {e['error']:.2g} | {100 * diff:+.1f} % | {100 * err:.1f} % | "
              f"{paired_text} | {d['steps_per_unit_strain']:.0f} | {seconds:.1f} | {d.get('newton_iterations', 0)} | "
              f"{d.get('fixed_point_passes', 0)} |")
    if args.png:
        pareto_plot(points, args.png, "error bars: paired error (combined where unpaired); red: explicit scheme")
        print(f"\n{args.png}")


def pareto_plot(points, png, title):
    """Signed error against wall seconds per strain: points are (number, label, difference, error, seconds, style),
    the style one of reference, explicit and implicit. Points are marked by number, with the labels listed below
    the axes: labels made of key=value pairs are too long to stand beside their points."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    colours = {"reference": "k", "explicit": "C3", "implicit": "C0"}
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.axhspan(-3, 3, color="0.9", label="±3 % of the reference")
    for number, _, diff, error, seconds, kind in points:
        ax.errorbar(seconds, 100 * diff, yerr=100 * error, fmt="o", color=colours[kind], capsize=2)
        ax.annotate(str(number), (seconds, 100 * diff), fontsize=7, xytext=(3, 3), textcoords="offset points")
    key = [f"{number:2d} {label}" for number, label, *_ in points]
    half = (len(key) + 1) // 2
    for column, lines in enumerate((key[:half], key[half:])):
        fig.text(0.01 + 0.5 * column, 0.0, "\n".join(lines), va="top", fontsize=5.5, family="monospace")
    ax.set_xscale("log")
    ax.set_xlabel("wall seconds per unit strain")
    ax.set_ylabel(r"$(\eta_r - \eta_r^{ref}) / \eta_r^{ref}$  [%]")
    ax.set_title(title, fontsize=8)
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(png, dpi=120, bbox_inches="tight")


if __name__ == "__main__":
    main()
