#!/usr/bin/python3
"""Markdown table of a flow curve from OUT/rate_*/summary.json: η_r (mean ± standard error) by contribution."""
import glob
import json
import os
import sys

COLUMNS = ["eta_r/total", "eta_r/hydrodynamic", "eta_r/contact", "eta_r/noncontact",
           "microstructure/contact_number", "microstructure/sliding_fraction", "velocity/reversal_fraction"]


def main(out):
    rows = []
    for path in glob.glob(os.path.join(out, "rate_*", "summary.json")):
        with open(path) as f:
            rows.append(json.load(f))
    rows.sort(key=lambda d: d["shear_rate"])
    head = ["γ̂", "status"] + [c.split("/")[-1] for c in COLUMNS] + ["steps/strain", "s/strain"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for d in rows:
        a = d["averages"]
        cells = [f"{d['shear_rate']:g}", d["status"]]
        for c in COLUMNS:
            cells.append(f"{a[c]['mean']:.3g} ± {a[c]['error']:.2g}" if c in a else "–")
        strain = max(d["strain"], 1e-300)
        cells += [f"{d['steps_per_unit_strain']:.0f}", f"{d['seconds']['wall'] / strain:.1f}"]
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1])
