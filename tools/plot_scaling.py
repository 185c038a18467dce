#!/usr/bin/python3
"""Cost per step and peak memory against N, from the CSV of build/stribeck_bench_scaling.

    tools/plot_scaling.py docs/scaling.csv docs/scaling.png

Left: ms per step, total and by phase, on log-log axes, with the power law fitted to the total from N = 10³ to
10⁵ (least squares in log-log) drawn over that range and extended as a dashed line. Right: peak memory (MiB) and
bytes per particle. Where the CSV has several rows for one N, the last one is drawn.
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PHASES = [  # CSV column, label
    ("solve_ms", "solve (CG)"),
    ("factorization_ms", "values + PC setup"),
    ("assembly_ms", "assembly"),
    ("other_ms", "stress + move"),
    ("observables_ms", "observables"),
    ("neighbour_ms", "neighbour list"),
]
FIT_FROM, FIT_TO = 1e3, 1e5


def rows_by_n(path):
    rows = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            rows[int(row["N"])] = {k: float(v) if v not in ("", None) else None for k, v in row.items()}
    return [rows[n] for n in sorted(rows)]


def power_fit(ns, ys):
    xs = [math.log(n) for n in ns]
    ls = [math.log(y) for y in ys]
    mx, my = sum(xs) / len(xs), sum(ls) / len(ls)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ls)) / sum((x - mx) ** 2 for x in xs)
    return slope, math.exp(my - slope * mx)


def main(csv_path, png_path):
    rows = rows_by_n(csv_path)
    ns = [r["N"] for r in rows]
    fig, (cost, memory) = plt.subplots(1, 2, figsize=(11, 4.5))

    cost.loglog(ns, [r["total_ms"] for r in rows], "o-", color="black", lw=2, label="total")
    for column, label in PHASES:
        values = [(r["N"], r[column]) for r in rows if r[column]]
        if values:
            cost.loglog(*zip(*values), ".-", lw=1, label=label)
    fitted = [r for r in rows if FIT_FROM <= r["N"] <= FIT_TO]
    if len(fitted) >= 2:
        slope, scale = power_fit([r["N"] for r in fitted], [r["total_ms"] for r in fitted])
        span = [fitted[0]["N"], fitted[-1]["N"]]
        cost.loglog(span, [scale * n**slope for n in span], "-", color="red", lw=3, alpha=0.4,
                    label=f"fit $N^{{{slope:.2f}}}$ ($10^3$–$10^5$)")
        if ns[-1] > span[-1]:
            tail = [span[-1], ns[-1]]
            cost.loglog(tail, [scale * n**slope for n in tail], "--", color="red", alpha=0.6)
    cost.set_xlabel("N (particles)")
    cost.set_ylabel("ms per step")
    cost.set_title("cost per step")
    cost.grid(True, which="both", alpha=0.3)
    cost.legend(fontsize=8)

    memory.loglog(ns, [r["peak_mib"] for r in rows], "o-", color="black", label="peak memory (MiB)")
    memory.set_xlabel("N (particles)")
    memory.set_ylabel("peak resident memory (MiB)")
    memory.grid(True, which="both", alpha=0.3)
    per_particle = memory.twinx()
    per_particle.semilogx(ns, [r["bytes_per_particle"] / 1024 for r in rows], "s--", color="tab:blue",
                          label="KiB per particle")
    per_particle.set_ylabel("KiB per particle", color="tab:blue")
    per_particle.set_ylim(bottom=0)
    memory.set_title("peak memory")
    lines = memory.get_legend_handles_labels()[0] + per_particle.get_legend_handles_labels()[0]
    labels = memory.get_legend_handles_labels()[1] + per_particle.get_legend_handles_labels()[1]
    memory.legend(lines, labels, fontsize=8, loc="upper left")

    fig.tight_layout()
    fig.savefig(png_path, dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
