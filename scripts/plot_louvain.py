#!/usr/bin/python3
"""Plot the Louvain erosional dam break's profiles (sekiryu_measure louvain).

Reads the test's printed output (one log per resolution) and draws the free surface and the bed top at each
printed time into one SVG for docs/validation.md. Needs Debian's python3-matplotlib (run with /usr/bin/python3).

    scripts/plot_louvain.py OUT.svg LABEL=LOG [LABEL=LOG ...]
"""
import re
import sys

import matplotlib

matplotlib.use("svg")
import matplotlib.pyplot as plt  # noqa: E402

matplotlib.rcParams["svg.hashsalt"] = "sekiryu"  # stable ids: a re-run with the same data gives the same file


def read_profiles(path):
    """Return {t: (x, surface, bed_top)} from one test log; refuse a log that holds no profile."""
    out, t = {}, None
    row = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            m = re.match(r"\s+t ([0-9.]+) s \(", line)
            if m:
                t, row = float(m.group(1)), {}
                continue
            m = re.match(r"\s+(x|surface|bed top) \(m\)\s*:(.*)", line)
            if m and t is not None:
                row[m.group(1)] = [float(v) for v in m.group(2).split()]
                if len(row) == 3:
                    out[t] = (row["x"], row["surface"], row["bed top"])
    if not out:
        raise SystemExit(f"{path}: no profile found (expected lines 't ... s (', 'x (m) :', 'surface (m):', 'bed top (m):')")
    return out


def main(argv):
    if len(argv) < 3 or any("=" not in a for a in argv[2:]):
        raise SystemExit(__doc__)
    runs = [(a.split("=", 1)[0], read_profiles(a.split("=", 1)[1])) for a in argv[2:]]
    times = sorted(runs[0][1])
    # the surge front: the farthest bin whose surface stands more than 5 mm above the undisturbed bed, read at the
    # flume's far end (the top particle + dp/2 there)
    print("front x (m) at t =", " ".join(f"{t:.2f} s" for t in times))
    for label, prof in runs:
        fronts = []
        for t in times:
            x, surf, _ = prof[t]
            fronts.append(max((xi for xi, zi in zip(x, surf) if xi > 0.5 and zi > surf[-1] + 0.005), default=0.5))
        print(f"  {label}:", " ".join(f"{f:.3f}" for f in fronts))
    fig, axes = plt.subplots(len(times), 1, figsize=(8, 2.1 * len(times)), sharex=True)
    styles = ["-", "--", "-.", ":"]
    for ax, t in zip(axes, times):
        for (label, prof), ls in zip(runs, styles):
            if t not in prof:
                continue
            x, surf, bed = prof[t]
            ax.plot(x, surf, ls, color="tab:blue", label=f"free surface, {label}")
            ax.plot(x, bed, ls, color="tab:brown", label=f"bed top, {label}")
        # the state at release (thesis Table 3.1 geometry), for reference
        ax.plot([0, 0.5, 0.5], [0.16, 0.16, 0.06], color="grey", lw=0.6, ls=":")
        ax.plot([0, 1.5], [0.06, 0.06], color="grey", lw=0.6, ls=":")
        ax.set_ylim(0, 0.18)
        ax.set_ylabel("z (m)")
        ax.text(0.99, 0.92, f"t = {t:.2f} s", transform=ax.transAxes, ha="right", va="top")
    axes[0].legend(loc="upper right", bbox_to_anchor=(0.88, 1.0), fontsize="small", ncol=2)
    axes[-1].set_xlabel("x (m); gate at 0.5 m")
    fig.tight_layout()
    fig.savefig(argv[1], metadata={"Date": None})


if __name__ == "__main__":
    main(sys.argv)
