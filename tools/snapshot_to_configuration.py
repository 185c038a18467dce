#!/usr/bin/python3
"""Write one stored snapshot of a run as a configuration file ("x y z radius" lines) that a scene can start
from with particles.configuration. Only positions and radii are carried: the tangential-spring history and the
Lees–Edwards offset start afresh, so take a snapshot at an integer strain of a cubic box, where the offset is
(almost) a whole box length.

    tools/snapshot_to_configuration.py RESULTS.h5 STRAIN OUT.txt

The snapshot nearest to STRAIN is taken; its strain is printed.
"""
import sys

import h5py
import numpy as np


def main(results, strain, out):
    with h5py.File(results, "r") as f:
        group = f["particles/all"]
        strains = group["position/strain"][:]
        index = int(np.argmin(np.abs(strains - strain)))
        positions = group["position/value"][index]
        radii = group["radius/value"][:]
        box = group["box/edges"][:]
    # Lees–Edwards offset of the snapshot, as a fraction of the box's x side; a fresh run starts at zero.
    shift = (strains[index] * box[1] / box[0]) % 1.0
    shift = min(shift, 1.0 - shift)
    # Pairs across the shear boundary see their gap change by at most the offset: a few 1e-2 is within the
    # skin and the asperity scale, more would put images into each other.
    if shift * box[0] > 0.01:
        print(f"warning: offset {shift * box[0]:.3g} left out", file=sys.stderr)
    if shift * box[0] > 0.05:
        sys.exit(f"{results}: the snapshot at strain {strains[index]:.6f} has a Lees–Edwards offset of "
                 f"{shift * box[0]:.3g} (mod the box); a run restarted from it begins at offset 0, so its images "
                 f"across the shear boundary would overlap. Take a snapshot where strain·Ly/Lx is an integer.")
    with open(out, "w") as o:
        o.write(f"# {results}, snapshot at strain {strains[index]:.6f}, box {box[0]:g} {box[1]:g} {box[2]:g}\n")
        for x, r in zip(positions, radii):
            o.write(f"{x[0]:.17g} {x[1]:.17g} {x[2]:.17g} {r:.17g}\n")
    print(f"{out}: {len(radii)} particles from strain {strains[index]:.6f}")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(sys.argv[1], float(sys.argv[2]), sys.argv[3])
