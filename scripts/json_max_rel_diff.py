#!/usr/bin/env python3
"""Compares two JSON files of the same shape (e.g. `mjls identify --json` of two
binaries): the keys, lengths and strings must be equal; prints the largest
relative difference |a - b| / max(|a|, |b|) of the numbers under "std", "ci95"
and elsewhere ("other"). Exits 1 if the shapes differ or a difference exceeds --tol.

usage: scripts/json_max_rel_diff.py OLD.json NEW.json [--tol 1e-12]
"""
import argparse
import json
import sys


def walk(a, b, path, worst):
    if isinstance(a, dict) and isinstance(b, dict) and a.keys() == b.keys():
        for k in a:
            walk(a[k], b[k], path + [k], worst)
    elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for x, y in zip(a, b):
            walk(x, y, path, worst)
    elif all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in (a, b)):
        kind = next((p for p in path if p in ("std", "ci95")), "other")
        rel = 0.0 if a == b else abs(a - b) / max(abs(a), abs(b))
        worst[kind] = max(worst.get(kind, 0.0), rel)
    elif a != b:
        sys.exit(f"json_max_rel_diff.py: {'/'.join(path)}: {a!r} vs {b!r}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--tol", type=float, default=1e-12, help="largest relative difference allowed")
    args = parser.parse_args()
    worst = {}
    with open(args.old) as a, open(args.new) as b:
        walk(json.load(a), json.load(b), [], worst)
    print(" ".join(f"{k}={v:.2g}" for k, v in sorted(worst.items())))
    return 1 if any(v > args.tol for v in worst.values()) else 0


if __name__ == "__main__":
    sys.exit(main())
