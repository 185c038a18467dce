#!/usr/bin/python3
"""Paired seed ensemble from one scan: every seed ran a setting under test and a reference, so the difference
is taken seed by seed and its error is the seed-to-seed scatter (single runs of dense frictional flow differ
by more than their blocked error bars between seeds and even between CPUs).

    tools/seed_ensemble.py SCAN_CSV [--pair particles.seed] [--reference time.dt=0]

SCAN_CSV is a scan's scan.csv (stribeck scan); each point's summary.json next to it gives the sliding fraction
and the Newton iterations. Points whose --reference key has the given value are the references; every other
completed point is compared with the reference of the same --pair value.
"""
import argparse
import csv
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from accuracy_ensemble import mean_and_error  # noqa: E402


def same_value(text, wanted):
    try:
        return float(text) == float(wanted)
    except ValueError:
        return text == wanted


def point_details(scan_dir, row):
    with open(os.path.join(scan_dir, row["point"], "summary.json")) as f:
        summary = json.load(f)
    attempts = summary["steps"] + summary.get("step_retries", 0)
    return {
        "eta": float(row["eta_r/total/mean"]),
        "error": float(row["eta_r/total/error"]),
        "sliding": summary["averages"]["microstructure/sliding_fraction"]["mean"],
        "steps_per_strain": float(row["steps_per_unit_strain"]),
        "newton_per_step": summary["newton_iterations"] / attempts if attempts else 0.0,
        "wall": float(row["seconds/wall"]),
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scan_csv")
    parser.add_argument("--pair", default="particles.seed")
    parser.add_argument("--reference", default="time.dt=0")
    args = parser.parse_args()
    ref_key, ref_value = args.reference.split("=", 1)
    scan_dir = os.path.dirname(os.path.abspath(args.scan_csv))
    with open(args.scan_csv) as f:
        rows = [r for r in csv.DictReader(f) if r["status"] == "completed"]
    for key in (args.pair, ref_key):
        if rows and key not in rows[0]:
            sys.exit(f"{args.scan_csv}: no column {key}")
    references = {r[args.pair]: point_details(scan_dir, r) for r in rows if same_value(r[ref_key], ref_value)}
    tested = [(r[args.pair], point_details(scan_dir, r)) for r in rows if not same_value(r[ref_key], ref_value)]
    pairs = [(seed, t, references[seed]) for seed, t in tested if seed in references]
    if not pairs:
        sys.exit(f"{args.scan_csv}: no {args.pair} completed both a reference ({args.reference}) and another setting")
    print(f"| {args.pair} | η_r | reference | difference | sliding fraction | reference sliding | steps/strain "
          "| reference steps/strain | Newton it./step | wall | reference wall |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    differences = []
    for seed, t, ref in pairs:
        difference = 100.0 * (t["eta"] / ref["eta"] - 1.0)
        differences.append(difference)
        print(f"| {seed} | {t['eta']:.0f} ± {t['error']:.0f} | {ref['eta']:.0f} ± {ref['error']:.0f} | "
              f"{difference:+.1f} % | {t['sliding']:.3f} | {ref['sliding']:.3f} | {t['steps_per_strain']:.0f} | "
              f"{ref['steps_per_strain']:.0f} | {t['newton_per_step']:.1f} | {t['wall']:.0f} s | {ref['wall']:.0f} s |")
    if len(pairs) < 2:
        return  # no seed-to-seed scatter from one seed
    mean, error = mean_and_error(differences)
    eta_t, eta_t_err = mean_and_error([t["eta"] for _, t, _ in pairs])
    eta_r, eta_r_err = mean_and_error([r["eta"] for _, _, r in pairs])
    print(f"\n{len(pairs)} seeds: η_r {eta_t:.0f} ± {eta_t_err:.0f} against {eta_r:.0f} ± {eta_r_err:.0f}; "
          f"difference {mean:+.1f} ± {error:.1f} % (seed-to-seed standard error)")


if __name__ == "__main__":
    main()
