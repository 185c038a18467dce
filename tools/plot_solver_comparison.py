#!/usr/bin/python3
"""Median time per solve against relative error, from the CSV of build/stribeck_bench_solvers.

    tools/plot_solver_comparison.py bench-solvers.csv docs/solver_comparison.png

One panel per system size; one marker per configuration. The four tolerances of one PETSc PC are joined
by a line, rtol 1e-4 at the right (largest error) to 1e-10 at the left. The reference configuration
(CHOLMOD supernodal METIS) has error 0 against itself, so it is drawn at the error floor of the axis.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

ERROR_FLOOR = 1e-16  # where an exact 0 is drawn on the log axis

PC_COLOURS = {
    "none": "#7f7f7f",
    "jacobi": "#bcbd22",
    "pbjacobi": "#2ca02c",
    "icc": "#1f77b4",
    "bjacobi": "#17becf",
    "gamg": "#9467bd",
    "hypre": "#e377c2",
    "cholesky": "#8c564b",
}
CHOLMOD_MARKERS = {  # (ordering, factor) -> marker; analysis reuse off is drawn hollow
    ("metis", "supernodal"): "s",
    ("amd", "supernodal"): "D",
    ("metis", "simplicial"): "^",
    ("amd", "simplicial"): "v",
}


def number(text):
    return float(text) if text not in ("", None) else None


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for key in ("median_ms", "max_error", "rtol"):
            r[key] = number(r[key])
        r["particles"] = int(r["particles"])
    return [r for r in rows if r["median_ms"] is not None]


def panel(ax, rows, show_labels):
    cholmod = [r for r in rows if r["backend"] == "cholmod"]
    for r in cholmod:
        marker = CHOLMOD_MARKERS.get((r["ordering"], r["factor"]), "o")
        hollow = r["analysis_reuse"] == "off"
        label = f"CHOLMOD {r['ordering']} {r['factor']}, analysis {'reused' if not hollow else 'redone'}"
        ax.scatter(max(r["max_error"], ERROR_FLOOR), r["median_ms"], marker=marker, s=55, color="black",
                   facecolors="none" if hollow else "black", zorder=3, label=label if show_labels else None)
    for pc, colour in PC_COLOURS.items():
        series = sorted((r for r in rows if r["backend"] == "petsc" and r["pc"] == pc), key=lambda r: -r["rtol"])
        if not series:
            continue
        xs = [max(r["max_error"], ERROR_FLOOR) for r in series]
        ys = [r["median_ms"] for r in series]
        ax.plot(xs, ys, "-o", color=colour, ms=5, lw=1.2, label=f"CG+{pc}, rtol 1e-4 … 1e-10" if show_labels else None)
    if cholmod:
        best = min(r["median_ms"] for r in cholmod)
        ax.axhline(best, color="black", ls=":", lw=0.8)
        ax.axhline(3 * best, color="black", ls="--", lw=0.8)
        ax.annotate("fastest CHOLMOD", (1, best), xycoords=("axes fraction", "data"), ha="right", va="bottom",
                    fontsize=7)
        ax.annotate("3 × fastest CHOLMOD", (1, 3 * best), xycoords=("axes fraction", "data"), ha="right",
                    va="bottom", fontsize=7)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("max relative error against CHOLMOD (0 drawn at 1e-16)")
    ax.set_ylabel("median time per solve (ms)")
    # Decades alone leave the N ≈ 300 panel with one labelled tick.
    ax.yaxis.set_major_locator(matplotlib.ticker.LogLocator(subs=(1, 2, 5)))
    ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.grid(True, which="major", alpha=0.3)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    rows = read(sys.argv[1])
    sizes = sorted({r["particles"] for r in rows})
    if not sizes:
        sys.exit(f"{sys.argv[1]}: no timed configurations")
    fig, axes = plt.subplots(1, len(sizes), figsize=(5.2 * len(sizes) + 3.2, 4.6), squeeze=False)
    for k, (ax, n) in enumerate(zip(axes[0], sizes)):
        subset = [r for r in rows if r["particles"] == n]
        panel(ax, subset, show_labels=(k == 0))
        ax.set_title(f"N = {n} ({6 * n} unknowns)")
    fig.legend(loc="center right", fontsize=7, frameon=False)
    fig.tight_layout(rect=(0, 0, 1 - 3.2 / (5.2 * len(sizes) + 3.2), 1))
    fig.savefig(sys.argv[2], dpi=130)


if __name__ == "__main__":
    main()
