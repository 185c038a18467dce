#!/usr/bin/python3
"""The steady microstructure of a scan's points, averaged over seeds: where the gaps sit, how many contacts slide,
and the mean friction coefficient, against the shear rate (docs/validation.md §3.1, claims 5 and 7).

    tools/microstructure_table.py SCAN [--seed particles.seed]

From each completed point's summary.json (`steady_histograms`): the most probable λ_c = h/h_r below 4 (bins of
0.1; the short-range forces end at λ_c = 2 and DLVO's decays over 4) and near contact (bins of 0.005 on [0.8, 1.2), where recorded); the probability of a listed pair
being deformed past the asperity deformation δ_c (λ_c < 0.95) and of being in first contact (0.95 ≤ λ_c < 1);
the contact number and sliding fraction; and the mean μ over contacts, from the μ density (bins of 0.05, so
±0.025). Each cell is the mean over the seeds ± their standard error (a single seed: its value).
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from accuracy_ensemble import mean_and_error  # noqa: E402
from flow_curve_table import number, read_scan  # noqa: E402

CONTACT_BINS = [0.8 + 0.005 * (k + 0.5) for k in range(80)]  # kGapContactHistogram, for files without its centres


def point_values(directory):
    with open(os.path.join(directory, "summary.json")) as f:
        s = json.load(f)
    h = s.get("steady_histograms", {})
    out = {}
    centres, pdf = h.get("gap_bin_centres"), h.get("microstructure/gap_pdf")
    if centres and pdf:
        width = centres[1] - centres[0]
        near = [k for k, c in enumerate(centres) if c < 4.0]  # the short-range forces' reach; beyond, the far tail
        out["mode"] = centres[max(near, key=pdf.__getitem__)]
    fine = h.get("microstructure/gap_pdf_contact")
    if fine:
        fc = h.get("gap_contact_bin_centres", CONTACT_BINS)
        width = fc[1] - fc[0]
        if sum(fine) * width >= 1e-3:  # a mode only where the window holds pairs (an empty one has none)
            out["fine_mode"] = fc[max(range(len(fine)), key=fine.__getitem__)]
        out["first"] = sum(p * width for c, p in zip(fc, fine) if 0.95 <= c < 1.0)
        # The wide bins end at 0.9 and 1.0, so the share below 0.95 needs the fine window (files without it: "–").
        out["below"] = sum(p * (centres[1] - centres[0]) for c, p in zip(centres, pdf) if c < 0.8) + \
            sum(p * width for c, p in zip(fc, fine) if c < 0.95)
    mu, mu_c = h.get("microstructure/mu_pdf"), h.get("mu_bin_centres")
    if mu and mu_c and sum(mu) > 0:
        width = mu_c[1] - mu_c[0]
        mass = sum(p * width for p in mu)
        out["mu"] = sum(c * p * width for c, p in zip(mu_c, mu)) / mass
    a = s["averages"]
    out["Z"] = a["microstructure/contact_number"]["mean"]
    out["sliding"] = a["microstructure/sliding_fraction"]["mean"]
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scan")
    parser.add_argument("--seed", default="particles.seed")
    args = parser.parse_args()
    directory, varied, rows = read_scan(args.scan)
    others = [k for k in varied if k not in ("flow.shear_rate", args.seed)]
    groups = {}
    for r in rows:
        if r["status"] != "completed":
            continue
        key = (tuple(r[k] for k in others), number(r["flow.shear_rate"]))
        groups.setdefault(key, []).append(point_values(os.path.join(directory, r["point"])))
    columns = [("mode", "λ_c mode below 4", "{:.2f}"), ("fine_mode", "λ_c mode near contact", "{:.3f}"),
               ("below", "P(λ_c < 0.95)", "{:.3f}"), ("first", "P(0.95 ≤ λ_c < 1)", "{:.3f}"),
               ("Z", "contact number", "{:.2f}"), ("sliding", "sliding fraction", "{:.2f}"), ("mu", "mean μ", "{:.2f}")]
    print("| " + " | ".join([*(k.split(".")[-1] for k in others), "γ̂", "seeds"] + [c[1] for c in columns]) + " |")
    print("|" + "---|" * (len(others) + 2 + len(columns)))
    for (values, rate), points in sorted(groups.items()):
        cells = [*values, f"{rate:g}", str(len(points))]
        for key, _, fmt in columns:
            have = [p[key] for p in points if key in p]
            if not have:
                cells.append("–")
                continue
            m, e = mean_and_error(have)
            cells.append(fmt.format(m) + ("" if math.isnan(e) else " ± " + fmt.format(e)))
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
