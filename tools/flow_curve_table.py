#!/usr/bin/python3
"""Markdown table of a flow curve from a scan's table (scan.csv, as `stribeck scan` writes it): η_r (mean ±
standard error) by contribution, contact number, sliding and reversal fractions, steps and wall seconds per unit
strain.

    tools/flow_curve_table.py SCAN [SCAN ...] [--x KEY]

SCAN is a scan's output directory or its scan.csv. KEY (default flow.shear_rate) is the first column; as
tools/plot_flow_curve.py draws one line per value of the other varied keys, this prints one table for each.
"""
import argparse
import csv
import math
import os
import sys

COLUMNS = ["eta_r/total", "eta_r/hydrodynamic", "eta_r/contact", "eta_r/noncontact",
           "microstructure/contact_number", "microstructure/sliding_fraction", "velocity/reversal_fraction"]


def read_scan(path):
    """(directory, varied keys, rows) of a scan's table; path is scan.csv or the scan's output directory."""
    csv_path = os.path.join(path, "scan.csv") if os.path.isdir(path) else path
    try:
        with open(csv_path, newline="") as f:
            reader = csv.DictReader(f)
            columns = reader.fieldnames or []
            rows = list(reader)
    except OSError as e:
        sys.exit(f"{csv_path}: {e.strerror}")
    if "point" not in columns or "status" not in columns:
        sys.exit(f"{csv_path}: not a scan table (no point and status columns)")
    # The varied keys are the columns between point and status, in the scan file's order.
    varied = columns[columns.index("point") + 1:columns.index("status")]
    return os.path.dirname(os.path.abspath(csv_path)), varied, rows


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def print_table(path, x):
    _, varied, rows = read_scan(path)
    if x not in varied:
        sys.exit(f"{path}: {x} is not a varied key; varied: {', '.join(varied) or 'none'} (choose one with --x)")
    others = [k for k in varied if k != x]
    groups = {}
    for r in rows:
        groups.setdefault(tuple(r[k] for k in others), []).append(r)
    head = [x.split(".")[-1], "status"] + [c.split("/")[-1] for c in COLUMNS] + ["steps/strain", "s/strain"]
    for values, members in groups.items():
        if others:
            print(", ".join(f"{k} = {v}" for k, v in zip(others, values)) + "\n")
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for r in sorted(members, key=lambda r: number(r[x])):
            cells = [r[x], r["status"]]
            for c in COLUMNS:
                mean, error = number(r[f"{c}/mean"]), number(r[f"{c}/error"])
                cells.append("–" if math.isnan(mean) else f"{mean:.3g} ± {error:.2g}")
            # scan.csv has no strain column; a run's strain is its steps over its steps per unit strain.
            per_strain, steps, wall = number(r["steps_per_unit_strain"]), number(r["steps"]), number(r["seconds/wall"])
            cells.append("–" if math.isnan(per_strain) else f"{per_strain:.0f}")
            cells.append(f"{wall * per_strain / steps:.1f}" if steps > 0 and not math.isnan(wall + per_strain) else "–")
            print("| " + " | ".join(cells) + " |")
        print()


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scan", nargs="+", help="a scan's output directory or its scan.csv")
    parser.add_argument("--x", default="flow.shear_rate", help="varied key of the first column")
    args = parser.parse_args()
    for path in args.scan:
        if len(args.scan) > 1:
            print(f"**{path}**\n")
        print_table(path, args.x)


if __name__ == "__main__":
    main()
