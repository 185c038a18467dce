#!/usr/bin/python3
"""Tiles a configuration file K times along each axis: a larger system with the same local structure.

    tools/tile_configuration.py IN OUT K [L]

IN is a configuration file (`x y z radius` lines, `# box = Lx Ly Lz` header; docs/scenes.md); L, the side of a
cubic box, stands in for a missing header. OUT holds K³ copies
in a box K times larger, with a Lees–Edwards offset of 0: a state sheared to a whole number of box lengths (an
offset near 0) keeps its contacts, so the tiled state has the stiffness of the original at K³ times its size
(the solver benchmarks of docs/performance.md use it to make stiff systems at large N).
"""
import sys


def main():
    if len(sys.argv) > 1 and sys.argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return
    if len(sys.argv) not in (4, 5):
        sys.exit("usage: " + __doc__.strip().split("\n\n")[1].strip())
    source, target, k = sys.argv[1], sys.argv[2], int(sys.argv[3])
    box, rows = ([float(sys.argv[4])] * 3 if len(sys.argv) == 5 else None), []
    with open(source) as f:
        for line in f:
            if line.startswith("#"):
                words = line[1:].split("=")
                if len(words) == 2 and words[0].strip() == "box":
                    box = [float(v) for v in words[1].split()]
                continue
            if line.strip():
                rows.append([float(v) for v in line.split()[:4]])
    if box is None:
        sys.exit(f"{source}: no '# box = Lx Ly Lz' line; give the box side L")
    with open(target, "w") as f:
        f.write(f"# {source} tiled {k} x {k} x {k}\n# box = {k * box[0]:.17g} {k * box[1]:.17g} {k * box[2]:.17g}\n")
        for a in range(k):
            for b in range(k):
                for c in range(k):
                    for x, y, z, r in rows:
                        f.write(f"{x + a * box[0]:.17g} {y + b * box[1]:.17g} {z + c * box[2]:.17g} {r:.17g}\n")
    print(f"{target}: {len(rows) * k ** 3} particles in a box of {k * box[0]:g} x {k * box[1]:g} x {k * box[2]:g}")


if __name__ == "__main__":
    main()
