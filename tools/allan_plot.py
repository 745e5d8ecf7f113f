#!/usr/bin/python3
"""Log-log plot of an Allan deviation curve written by `imuctl allan --csv`.

Usage: allan_plot.py CURVE.csv OUT.png [TITLE]
CURVE.csv: tau_s, then one adev_<axis>_<unit> column per axis (deg_s or m_s2).
Draws each axis and the -1/2 and +1/2 slope guides through the first and last point.
Needs numpy and matplotlib (Debian python3-numpy, python3-matplotlib).
"""
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DPI = 90
SIZE = (7.0, 5.0)
UNITS = {"deg_s": "deg/s", "m_s2": "m/s²"}


def main(argv):
    if len(argv) not in (3, 4):
        sys.exit(__doc__)
    src, out = argv[1], argv[2]
    title = argv[3] if len(argv) == 4 else src
    d = np.genfromtxt(src, delimiter=",", names=True)
    if d.size < 2:
        sys.exit(f"allan_plot.py: {src}: fewer than two rows")
    tau = d["tau_s"]
    cols = [c for c in d.dtype.names if c.startswith("adev_")]
    if not cols:
        sys.exit(f"allan_plot.py: {src}: no adev_* column")
    unit = UNITS.get(cols[0].split("_", 2)[2], cols[0].split("_", 2)[2])
    fig, ax = plt.subplots(figsize=SIZE)
    for c in cols:
        ax.loglog(tau, d[c], marker=".", lw=1, label=c.split("_")[1])
    ref = d[cols[0]]
    ax.loglog(tau, ref[0] * np.sqrt(tau[0] / tau), color="gray", lw=0.7, ls="--",
              label="slope -1/2 (angle random walk)")
    ax.loglog(tau, ref[-1] * np.sqrt(tau / tau[-1]), color="gray", lw=0.7, ls=":",
              label="slope +1/2 (rate random walk)")
    ax.set_xlabel("τ [s]")
    ax.set_ylabel(f"Allan deviation σ(τ) [{unit}]")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"Allan deviation - {title}", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


if __name__ == "__main__":
    main(sys.argv)
