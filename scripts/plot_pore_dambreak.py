#!/usr/bin/python3
"""The two-layer pore-pressure dam break (docs/validation.md, "Pore-water pressure"): the bed's
excess pore pressure under the column and beyond it against time, from sekiryu_measure logs.

usage: plot_pore_dambreak.py OUT.svg "label=file.log" ...
Each log is the output of `sekiryu_measure pore-dambreak ...` (one run). Needs python3-matplotlib.
"""
import sys

import matplotlib

matplotlib.use("svg")
import matplotlib.pyplot as plt  # noqa: E402

matplotlib.rcParams["svg.hashsalt"] = "sekiryu"  # stable ids: the same data gives the same file


def series(path):
    t, under, beyond = [], [], []
    with open(path) as f:
        for line in f:
            parts = line.replace("/", " ").split()
            if len(parts) == 6 and parts[0][0].isdigit() and "." in parts[0]:
                t.append(float(parts[0]))
                under.append(float(parts[1]))
                beyond.append(float(parts[2]))
    if not t:
        sys.exit(f"{path}: no series rows (is it a pore-dambreak log?)")
    return t, under, beyond


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    fig, ax = plt.subplots(figsize=(7, 4))
    for arg in sys.argv[2:]:
        label, _, path = arg.partition("=")
        t, under, beyond = series(path)
        line, = ax.plot(t, under, label=f"{label}: under the column (x < 0.5 m)")
        ax.plot(t, beyond, "--", color=line.get_color(), label=f"{label}: beyond it")
    ax.axhline(0, color="grey", lw=0.5)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("bed excess pore pressure, mean (Pa)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(sys.argv[1])


if __name__ == "__main__":
    main()
