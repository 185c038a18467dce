#!/usr/bin/python3
"""Time series of a run: observables of results.h5 against strain.

    tools/plot_time_series.py RESULTS_H5 PNG [observable ...]

Observables are named as under /observables (eta_r/total, N1, microstructure/contact_number, ...); the default
is η_r with its hydrodynamic, contact and non-contact contributions. Each value is the average over its sample
interval, drawn at the interval's end. A dotted line marks flow.steady_from, where the averages of summary.json
begin.
"""
import argparse
import sys
import tomllib

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DEFAULT = ["eta_r/total", "eta_r/hydrodynamic", "eta_r/contact", "eta_r/noncontact"]


def scene_of(f):
    text = f["/parameters/scene"][()]
    return tomllib.loads(text.decode() if isinstance(text, bytes) else text)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("results_h5")
    parser.add_argument("png")
    parser.add_argument("observables", nargs="*", default=DEFAULT)
    args = parser.parse_args()

    with h5py.File(args.results_h5, "r") as f:
        scene = scene_of(f)
        fig, ax = plt.subplots(figsize=(7.2, 4.2))
        drawn = 0
        for name in args.observables:
            group = f.get("/observables/" + name)
            if group is None or "value" not in group:
                print(f"{args.results_h5}: no observable {name}, skipped", file=sys.stderr)
                continue
            value = group["value"][()]
            if value.ndim != 1:
                print(f"{args.results_h5}: {name} is not a scalar series, skipped", file=sys.stderr)
                continue
            ax.plot(group["strain"][()], value, linewidth=1.0, label=name)
            drawn += 1
        if not drawn:
            sys.exit(f"{args.results_h5}: none of the observables {', '.join(args.observables)} found")
        steady = scene.get("flow", {}).get("steady_from")
        if steady is not None:
            ax.axvline(steady, color="grey", linestyle=":", linewidth=1.0, label="steady_from")
        rate = scene.get("flow", {}).get("shear_rate")
        n = f["/parameters/N"][()] if "/parameters/N" in f else None
        phi = f["/parameters/phi"][()] if "/parameters/phi" in f else None
        title = [f"$\\hat{{\\gamma}}$ = {rate:g}" if rate is not None else "",
                 f"N = {n:.0f}" if n is not None else "", f"$\\phi$ = {phi:.3f}" if phi is not None else ""]
        ax.set_title(", ".join(t for t in title if t), fontsize=10)
    ax.set_xlabel("strain")
    ax.set_ylabel(r"$\eta_r$" if all(o.startswith("eta_r") for o in args.observables) else "value")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, frameon=False)
    fig.savefig(args.png, dpi=150, bbox_inches="tight")


if __name__ == "__main__":
    main()
