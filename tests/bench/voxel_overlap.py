#!/usr/bin/env python3
"""voxel_overlap.py: how many voxels two exported maps share, and how many lie within one voxel.

Usage: voxel_overlap.py A.ply B.ply [--voxel 0.05] [--names A B] [--brief]

Both files are `exomap export cloud` output: binary little-endian PLY, one float x y z per
occupied voxel centre. Prints, for each map, its voxel count, the voxels the other map has
too, and of the rest how many have a voxel of the other map among their 26 neighbours
("within one voxel") and how many do not ("beyond one voxel"). --brief prints one line:
each map's voxel count and how many of them lie beyond one voxel of the other map.
"""
import argparse
import math
import struct
import sys


def voxel_keys(path, voxel):
    """The integer voxel index of every point of a binary little-endian x y z float PLY."""
    data = open(path, "rb").read()
    marker = b"end_header\n"
    start = data.find(marker)
    if start < 0 or b"binary_little_endian" not in data[:start]:
        sys.exit(f"voxel_overlap.py: {path} is not a binary little-endian PLY")
    start += len(marker)
    count = (len(data) - start) // 12
    values = struct.unpack_from(f"<{3 * count}f", data, start)
    return {tuple(math.floor(values[3 * i + j] / voxel) for j in range(3)) for i in range(count)}


def within_one_voxel(key, others):
    x, y, z = key
    return any((x + dx, y + dy, z + dz) in others
               for dx in (-1, 0, 1) for dy in (-1, 0, 1) for dz in (-1, 0, 1))


def report(name, mine, others):
    only_mine = mine - others
    near = sum(1 for key in only_mine if within_one_voxel(key, others))
    beyond = len(only_mine) - near
    shared = len(mine) - len(only_mine)
    total = max(len(mine), 1)
    print(f"{name}: {len(mine)} voxels, {shared} shared ({100 * shared / total:.2f} %), "
          f"{len(only_mine)} not in the other: {near} within one voxel of it, "
          f"{beyond} beyond ({100 * beyond / total:.3f} % of {name}'s voxels)")


def beyond_one_voxel(mine, others):
    return sum(1 for key in mine - others if not within_one_voxel(key, others))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a")
    parser.add_argument("b")
    parser.add_argument("--voxel", type=float, default=0.05, help="voxel edge in metres")
    parser.add_argument("--names", nargs=2, default=None, metavar=("A", "B"))
    parser.add_argument("--brief", action="store_true", help="one line of counts")
    args = parser.parse_args()
    names = args.names or [args.a, args.b]
    a, b = voxel_keys(args.a, args.voxel), voxel_keys(args.b, args.voxel)
    if args.brief:
        print(f"{names[0]} {len(a)} ({beyond_one_voxel(a, b)} beyond one voxel of {names[1]}'s), "
              f"{names[1]} {len(b)} ({beyond_one_voxel(b, a)} beyond one voxel of {names[0]}'s)")
        return
    report(names[0], a, b)
    report(names[1], b, a)


if __name__ == "__main__":
    main()
