#!/usr/bin/python3
"""μ against λ_c = h/h_r for the three friction laws, from `stribeck friction-laws` (the engine's own laws).

    tools/plot_friction_laws.py [build/stribeck] [docs/friction_laws.png]
"""
import csv
import io
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(binary="build/stribeck", out="docs/friction_laws.png"):
    text = subprocess.run([binary, "friction-laws", "--points", "400"], check=True, capture_output=True,
                          text=True).stdout
    rows = list(csv.DictReader(io.StringIO(text)))
    lam = [float(r["lambda_c"]) for r in rows]
    fig, ax = plt.subplots(figsize=(6, 4))
    for law, colour in (("log_decay", "C0"), ("brizmer", "C1"), ("exponential", "C2")):
        ax.plot(lam, [float(r[law]) for r in rows], colour, label=law.replace("_", "-"))
        ax.plot(lam, [float(r[law + "_unclamped"]) for r in rows], colour, ls=":", lw=0.8)
    ax.set_xlabel(r"$\lambda_c = h/h_r$  (0: base spheres touch, 1: first asperity contact)")
    ax.set_ylabel(r"friction coefficient $\mu$")
    ax.set_ylim(-0.3, 1.5)
    ax.axhspan(0, 1, color="0.93", zorder=0)
    ax.set_title("Friction laws (solid: clamped to [0, 1]; dotted: unclamped)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main(*sys.argv[1:])
