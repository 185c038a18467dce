#!/usr/bin/python3
"""Steady-state distribution of the scaled gap λ_c = h/h_r, one curve per results file.

    tools/plot_gap_histograms.py RESULTS_H5 [MORE_H5 ...] PNG [--log]

Each results.h5 holds /observables/microstructure/gap_pdf, one probability density per sample interval, on the
bins of /observables/histogram_bins/gap_lambda_c. The curve is their average over the intervals that lie at
strain >= flow.steady_from, weighted by each interval's strain, as summary.json's steady histograms are.
"""
import argparse
import os
import sys
import tomllib

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def steady_pdf(path):
    with h5py.File(path, "r") as f:
        text = f["/parameters/scene"][()]
        scene = tomllib.loads(text.decode() if isinstance(text, bytes) else text)
        if "/observables/microstructure/gap_pdf" not in f:
            sys.exit(f"{path}: no /observables/microstructure/gap_pdf")
        bins = f["/observables/histogram_bins/gap_lambda_c/value"][0]
        pdf = f["/observables/microstructure/gap_pdf/value"][()]
        strain = f["/observables/microstructure/gap_pdf/strain"][()]
    steady_from = scene.get("flow", {}).get("steady_from", 0.0)
    start = np.concatenate(([0.0], strain[:-1]))  # each sample averages the interval since the previous one
    weight = np.where(start >= steady_from - 1e-12, strain - start, 0.0)
    if weight.sum() <= 0:
        print(f"{path}: no sample interval at strain >= {steady_from}; averaging all of them", file=sys.stderr)
        weight = strain - start
    return bins, (pdf * weight[:, None]).sum(axis=0) / weight.sum(), scene


def label_of(path, scene):
    rate = scene.get("flow", {}).get("shear_rate")
    where = os.path.basename(os.path.dirname(os.path.abspath(path)))
    return (f"$\\hat{{\\gamma}}$ = {rate:g}  " if rate is not None else "") + f"({where})"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("files", nargs="+", help="RESULTS_H5 [MORE_H5 ...] PNG")
    parser.add_argument("--log", action="store_true", help="logarithmic density axis")
    args = parser.parse_args()
    if len(args.files) < 2:
        parser.error("give at least one results file and the PNG to write")
    *inputs, png = args.files

    fig, ax = plt.subplots(figsize=(7.2, 4.2))
    for path in inputs:
        bins, pdf, scene = steady_pdf(path)
        ax.plot(bins, pdf, drawstyle="steps-mid", linewidth=1.2, label=label_of(path, scene))
    ax.set_xlabel(r"$\lambda_c = h / h_r$")
    ax.set_ylabel(r"$P(\lambda_c)$")
    if args.log:
        ax.set_yscale("log")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, frameon=False)
    fig.savefig(png, dpi=150, bbox_inches="tight")


if __name__ == "__main__":
    main()
