#!/usr/bin/python3
"""Markdown table of a flow curve from OUT/rate_*/summary.json: η_r (mean ± standard error) by contribution.

    tools/flow_curve_table.py OUT                      # the table of one tools/flow_curve.sh directory
    tools/flow_curve_table.py --csv CSV OUT [OUT ...]  # several, as a scan-style CSV for plot_flow_curve.py
    tools/flow_curve_table.py --csv CSV LABEL=OUT ...   # the same, one line per LABEL (e.g. per scheme)

The CSV has the layout of `stribeck scan`'s scan.csv (point, the varied keys, status, <observable>/mean and
/error), so that tools/plot_flow_curve.py draws one line per value of the varied key other than
flow.shear_rate: contact.kn, or "setting" when the OUTs are labelled.
"""
import argparse
import csv
import glob
import json
import os
import tomllib

COLUMNS = ["eta_r/total", "eta_r/hydrodynamic", "eta_r/contact", "eta_r/noncontact",
           "microstructure/contact_number", "microstructure/sliding_fraction", "velocity/reversal_fraction"]


def runs(out):
    rows = []
    for path in glob.glob(os.path.join(out, "rate_*", "summary.json")):
        with open(path) as f:
            summary = json.load(f)
        with open(os.path.join(os.path.dirname(path), "scene.toml"), "rb") as f:
            summary["scene"] = tomllib.load(f)
        rows.append(summary)
    return sorted(rows, key=lambda d: d["shear_rate"])


def print_table(out):
    head = ["γ̂", "status"] + [c.split("/")[-1] for c in COLUMNS] + ["steps/strain", "s/strain"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for d in runs(out):
        a = d["averages"]
        cells = [f"{d['shear_rate']:g}", d["status"]]
        for c in COLUMNS:
            cells.append(f"{a[c]['mean']:.3g} ± {a[c]['error']:.2g}" if c in a else "–")
        strain = max(d["strain"], 1e-300)
        cells += [f"{d['steps_per_unit_strain']:.0f}", f"{d['seconds']['wall'] / strain:.1f}"]
        print("| " + " | ".join(cells) + " |")


def write_csv(path, outs):
    labelled = [out.partition("=") for out in outs]
    key = "setting" if any(sep for _, sep, _ in labelled) else "contact.kn"
    fields = ["point", key, "flow.shear_rate", "status"]
    fields += [f"{c}/{what}" for c in COLUMNS for what in ("mean", "error")]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for label, sep, out in labelled:
            if not sep:
                label, out = "", label
            for d in runs(out):
                row = {"point": f"{out}:{d['shear_rate']:g}",
                       key: label if key == "setting" else d["scene"]["contact"]["kn"],
                       "flow.shear_rate": d["shear_rate"], "status": d["status"]}
                for c in COLUMNS:
                    for what in ("mean", "error"):
                        row[f"{c}/{what}"] = d["averages"].get(c, {}).get(what, "")
                w.writerow(row)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--csv", help="write the runs of every OUT as one scan-style CSV instead")
    parser.add_argument("out", nargs="+")
    args = parser.parse_args()
    if args.csv:
        write_csv(args.csv, args.out)
    else:
        for out in args.out:
            print_table(out)


if __name__ == "__main__":
    main()
