#!/usr/bin/python3
"""Projected strong and weak scaling of one step over MPI ranks, from the measured single-core phase costs of
docs/scaling.csv and the halo and reduction volumes of a spatial decomposition (docs/performance.md §10).

    tools/scaling_model.py [docs/scaling.csv] [--ranks 1,2,4,...,1024] [--sizes 1e6,1e7] [--weak 1e4,1e5]
                           [--latency 2e-6] [--reduction 3e-6] [--bandwidth 3e9] [--png PNG] [--replicated]
                           [--reference 1e5 | --cache]

Model of one step on P ranks, N particles, n = N/P per rank:
- compute: each phase of the measured step (assembly, matrix values and preconditioner setup, CG, stress and
  move, observables) costs its measured time per particle at the reference size (10⁵, where the matrix is far
  out of the cache, as it is for every rank of a fully loaded node sharing its memory bandwidth), times n.
  --cache instead takes the time per particle measured nearest n (interpolated in log N), so that a rank whose
  matrix fits in the cache is as fast per particle as the small serial runs were: an optimistic bound, since
  the serial runs had the memory bandwidth of a whole (two-core) machine to themselves.
- halo: a 3-D block decomposition of the cubic box (P factored as evenly as possible); every rank receives the
  particles within the pair range r of its block (r = 3.5 a: the largest listed pair, two radii of 1.4 and the
  lubrication cut-off) from up to 26 neighbours: once per CG iteration their velocities (6 doubles), once per
  step their positions and the solved velocities (9 doubles). Each message costs latency + bytes / bandwidth.
- pairs across block boundaries are evaluated by both ranks (each assembles its own rows): the assembly's cost
  grows by the fraction of such pairs, 3/8 of the ghosts per own particle.
- reductions: CG's three global dot products per iteration (PETSc's CG with the unpreconditioned norm), each
  reduction latency × ceil(log2 P), plus the step's few (stress, observables, step size: 4).
- --replicated: the present MPI mode instead, where every rank does everything but the CG solve and the
  matrix values (docs/scaling.md), which are split.
The network figures are assumptions (typical of an InfiniBand cluster with one rank per core), not measured;
the single-core costs are measured on this machine (docs/scaling.md §2).
"""
import argparse
import csv
import math
import os
import sys

PHASES = ["assembly_ms", "factorization_ms", "solve_ms", "other_ms", "observables_ms"]
PAIR_RANGE = 3.5       # a: the largest centre distance of a listed pair without the skin
PHI = 0.57
MEAN_VOLUME = 0.5 * (4 / 3) * math.pi * (1.0 + 1.4 ** 3)  # the 1 : 1.4 mix in equal volume shares, per particle
STEP_REDUCTIONS = 4


def read_costs(path):
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            n = float(r["N"])
            rows.append({"N": n, "cg": float(r["cg_iterations"]),
                         **{p: float(r[p]) / 1e3 / n for p in PHASES}})  # seconds per particle per step
    if not rows:
        sys.exit(f"{path}: no rows")
    return sorted(rows, key=lambda r: r["N"])


def per_particle(costs, n, phase, reference=None):
    """The phase's seconds per particle at size n (at `reference` when given), interpolated in log N."""
    if reference:
        n = reference
    if n <= costs[0]["N"]:
        return costs[0][phase]
    if n >= costs[-1]["N"]:
        return costs[-1][phase]
    for lo, hi in zip(costs, costs[1:]):
        if lo["N"] <= n <= hi["N"]:
            t = (math.log(n) - math.log(lo["N"])) / (math.log(hi["N"]) - math.log(lo["N"]))
            return lo[phase] + t * (hi[phase] - lo[phase])
    return costs[-1][phase]


def factor3(p):
    """P as px·py·pz, as even as possible."""
    best = (p, 1, 1)
    for x in range(1, p + 1):
        if p % x:
            continue
        for y in range(1, p // x + 1):
            if (p // x) % y:
                continue
            z = p // x // y
            if max(x, y, z) - min(x, y, z) < max(best) - min(best):
                best = (x, y, z)
    return best


def halo(total, p):
    """(ghost particles per rank, neighbour ranks) for a block decomposition of a cubic box holding `total`."""
    if p == 1:
        return 0.0, 0
    side = (total * MEAN_VOLUME / PHI) ** (1 / 3)
    density = total / side ** 3
    dims = factor3(p)
    block = [side / d for d in dims]
    # Along an axis with a single block the rank is its own periodic neighbour: no ghosts that way.
    grown = [b + 2 * PAIR_RANGE if d > 1 else b for b, d in zip(block, dims)]
    ghosts = density * (math.prod(grown) - math.prod(block))
    neighbours = 3 ** sum(d > 1 for d in dims) - 1
    return ghosts, neighbours


def step_time(costs, total, p, args):
    n = total / p
    at = None if args.cache else args.reference
    iterations = per_particle(costs, n, "cg")
    compute = {ph: per_particle(costs, n, ph, at) * n for ph in PHASES}
    if args.replicated:
        # Everything but the solve and the values is done by every rank for all N particles.
        for ph in ("assembly_ms", "other_ms", "observables_ms"):
            compute[ph] = per_particle(costs, total, ph, at) * total
    ghosts, neighbours = halo(total, p)
    if not args.replicated:
        # A pair across a block boundary is evaluated by both ranks, each for its own rows. A ghost within r of
        # a planar boundary has on average 3/16 of its neighbours (those within r) across it, and a particle
        # has 2 × 5.72 listed neighbours (docs/scaling.md), against 5.72 pairs per own particle.
        compute["assembly_ms"] *= 1 + (3 / 16) * 2 * ghosts / n
    message = lambda doubles: neighbours * args.latency + ghosts * doubles * 8 / args.bandwidth  # noqa: E731
    halo_time = iterations * message(6) + message(9)
    if args.replicated and p > 1:
        # The solution is gathered to every rank after each solve: 6N doubles through each rank.
        halo_time = iterations * message(6) + args.latency * math.log2(p) + 6 * total * 8 / args.bandwidth
    levels = math.ceil(math.log2(p)) if p > 1 else 0
    reductions = (3 * iterations + STEP_REDUCTIONS) * args.reduction * levels
    return sum(compute.values()), halo_time, reductions


def numbers(text):
    return [int(float(v)) for v in text.split(",") if v]


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("csv", nargs="?", default=os.path.join(here, "..", "docs", "scaling.csv"))
    parser.add_argument("--ranks", default="1,2,4,8,16,32,64,128,256,512,1024")
    parser.add_argument("--sizes", default="1e6,1e7", help="N for strong scaling")
    parser.add_argument("--weak", default="1e4,1e5", help="particles per rank for weak scaling")
    parser.add_argument("--latency", type=float, default=2e-6, help="seconds per point-to-point message")
    parser.add_argument("--reduction", type=float, default=3e-6, help="seconds per level of a global reduction")
    parser.add_argument("--bandwidth", type=float, default=3e9, help="bytes per second into one rank")
    parser.add_argument("--replicated", action="store_true", help="the present mode: only the solve split")
    parser.add_argument("--reference", type=float, default=1e5, help="N whose cost per particle every rank has")
    parser.add_argument("--cache", action="store_true", help="cost per particle at each rank's own n instead")
    parser.add_argument("--png")
    args = parser.parse_args()
    costs = read_costs(args.csv)
    ranks = numbers(args.ranks)
    print(f"model: {'replicated assembly (present MPI mode)' if args.replicated else 'distributed assembly'}; "
          f"latency {args.latency:g} s, reduction {args.reduction:g} s per level, bandwidth {args.bandwidth:g} B/s; "
          f"cost per particle {'at each rank’s n' if args.cache else f'of N = {args.reference:.0e}'}\n")
    def table(title, head, rows):
        print(title + "\n")
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for row in rows:
            print("| " + " | ".join(row) + " |")
        print()

    for total in numbers(args.sizes):
        base = sum(step_time(costs, total, 1, args))
        rows = []
        for p in ranks:
            c, h, r = step_time(costs, total, p, args)
            t = c + h + r
            rows.append([str(p), f"{total / p:.0f}", f"{halo(total, p)[0]:.0f}", f"{t:.4g}", f"{base / t:.1f}",
                         f"{base / t / p:.0%}", f"{c / t:.0%}", f"{h / t:.0%}", f"{r / t:.0%}"])
        table(f"**strong scaling, N = {total:.0e}** (one rank: {base:.2f} s per step)",
              ["ranks", "particles per rank", "ghosts per rank", "s per step", "speed-up", "efficiency", "compute",
               "halo", "reductions"], rows)
    for n in numbers(args.weak):
        base = sum(step_time(costs, n, 1, args))
        rows = []
        for p in ranks:
            c, h, r = step_time(costs, n * p, p, args)
            t = c + h + r
            rows.append([str(p), f"{n * p:.0e}", f"{t:.4g}", f"{base / t:.0%}", f"{h / t:.0%}", f"{r / t:.0%}"])
        table(f"**weak scaling, {n:.0e} particles per rank** (one rank: {base:.3f} s per step)",
              ["ranks", "N", "s per step", "efficiency", "halo", "reductions"], rows)
    if args.png:
        import copy

        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for k, total in enumerate(numbers(args.sizes)):
            for replicated in (False, True):
                mode = copy.copy(args)
                mode.replicated = replicated
                base = sum(step_time(costs, total, 1, mode))
                eff = [base / sum(step_time(costs, total, p, mode)) / p for p in ranks]
                ax.plot(ranks, eff, marker="o" if not replicated else ".", linestyle="-" if not replicated else "--",
                        color=f"C{k}", label=f"N = {total:.0e}, " + ("replicated assembly (today)" if replicated
                                                                     else "distributed assembly"))
        ax.set_xscale("log", base=2)
        ax.set_ylim(0, 1.05)
        ax.set_xlabel("MPI ranks")
        ax.set_ylabel("parallel efficiency (projected)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, frameon=False)
        fig.savefig(args.png, dpi=150, bbox_inches="tight")

if __name__ == "__main__":
    main()
