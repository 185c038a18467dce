#!/usr/bin/python3
"""Flow curves over seeds: η_r against the shear rate, each point the mean over the seeds (generated
configurations) of a scan, with an error that combines the seeds' spread and each run's blocked error.

    tools/seed_flow_curves.py SCAN[=LABEL] [SCAN[=LABEL] ...] [--png PNG] [--seed particles.seed]
                              [--x flow.shear_rate] [--columns eta_r/total,eta_r/contact,...] [--title TEXT]

SCAN is a scan's output directory or its scan.csv; the points of one curve are its completed points grouped by
the --x key (flow.shear_rate; flow.stress for a stress-controlled scan, whose column shear_rate is then the
measured rate), and by any other varied key but the seed, each its own curve. For n seeds with means x_i and
blocked standard errors σ_i the point is x̄ = Σ x_i / n and its error the larger of the seeds' standard error
s/√n and the propagated blocked error √(Σ σ_i²)/n: with two or three seeds s is itself uncertain by 50–70 %, so
neither alone is trusted. Prints one Markdown table per curve (rate, seeds, and each column as x̄ ± error)
and draws the total on log-log axes with error bars when --png is given.
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from accuracy_ensemble import mean_and_error  # noqa: E402
from flow_curve_table import number, read_scan  # noqa: E402


def combine(values, errors):
    """(mean, error) over seeds: the larger of the spread's standard error and the propagated blocked error."""
    mean, spread = mean_and_error(values)
    blocked = math.sqrt(sum(e * e for e in errors)) / len(values)
    return mean, blocked if math.isnan(spread) else max(spread, blocked)


def curves(path, seed_key, columns, x="flow.shear_rate"):
    """{label of the other varied keys: [(rate, seeds, {column: (mean, error)}), ...]} of one scan."""
    _, varied, rows = read_scan(path)
    if x not in varied:
        sys.exit(f"{path}: {x} is not a varied key (varied: {', '.join(varied)})")
    others = [k for k in varied if k not in (x, seed_key)]
    groups = {}
    for r in rows:
        if r["status"] != "completed":
            continue
        key = ", ".join(f"{k.split('.')[-1]} = {r[k]}" for k in others)
        groups.setdefault(key, {}).setdefault(number(r[x]), []).append(r)
    out = {}
    for key, by_rate in groups.items():
        points = []
        for rate in sorted(by_rate):
            members = by_rate[rate]
            cells = {}
            for c in columns:
                values = [number(m[f"{c}/mean"]) for m in members]
                errors = [number(m[f"{c}/error"]) for m in members]
                if all(math.isfinite(v) for v in values):
                    cells[c] = combine(values, [e if math.isfinite(e) else 0.0 for e in errors])
            points.append((rate, sorted(m.get(seed_key, "") for m in members), cells))
        out[key] = points
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scans", nargs="+", help="SCAN or SCAN=LABEL")
    parser.add_argument("--png", help="draw η_r against γ̂ here")
    parser.add_argument("--seed", default="particles.seed", help="the varied key the points are averaged over")
    parser.add_argument("--columns", default="eta_r/total,eta_r/hydrodynamic,eta_r/contact,eta_r/noncontact,"
                        "microstructure/contact_number,microstructure/sliding_fraction")
    parser.add_argument("--x", default="flow.shear_rate", help="the varied key of the abscissa")
    parser.add_argument("--title", default="")
    args = parser.parse_args()
    columns = [c for c in args.columns.split(",") if c]
    drawn = []
    for item in args.scans:
        path, _, label = item.partition("=")
        label = label or os.path.basename(os.path.abspath(path))
        for key, points in curves(path, args.seed, columns, args.x).items():
            name = label + (f" ({key})" if key else "")
            print(f"**{name}**\n")
            head = ["γ̂" if args.x == "flow.shear_rate" else args.x.split(".")[-1], "seeds"] + [c.replace("microstructure/", "") for c in columns]
            print("| " + " | ".join(head) + " |")
            print("|" + "---|" * len(head))
            for rate, seeds, cells in points:
                row = [f"{rate:g}", " ".join(seeds)]
                row += [f"{cells[c][0]:.3g} ± {cells[c][1]:.2g}" if c in cells else "–" for c in columns]
                print("| " + " | ".join(row) + " |")
            print()
            drawn.append((name, points))
    if args.png:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6.4, 4.4))
        for name, points in drawn:
            pts = [(r, c["eta_r/total"], len(s)) for r, s, c in points if "eta_r/total" in c]
            if not pts:
                continue
            counts = sorted({n for _, _, n in pts})
            seeds = f"{counts[0]}" if len(counts) == 1 else f"{counts[0]}–{counts[-1]}"
            ax.errorbar([p[0] for p in pts], [p[1][0] for p in pts], yerr=[p[1][1] for p in pts], marker="o",
                        capsize=3, label=f"{name} ({seeds} seeds)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(r"$\hat{\gamma}$" if args.x == "flow.shear_rate" else args.x)
        ax.set_ylabel(r"$\eta_r$ (mean over seeds)")
        if args.title:
            ax.set_title(args.title, fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8, frameon=False)
        fig.savefig(args.png, dpi=150, bbox_inches="tight")


if __name__ == "__main__":
    main()
