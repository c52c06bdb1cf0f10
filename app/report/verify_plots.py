#!/usr/bin/env python3
"""Plots of `forcechain verify`: error against run time and against h, one line per case.

usage: verify_plots.py VERIFY_DIR   (reads VERIFY_DIR/summary.json, writes the PNGs there)
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def save(fig, path):
    tmp = path + ".partial.png"
    fig.savefig(tmp, dpi=120, bbox_inches="tight")
    os.replace(tmp, path)
    plt.close(fig)


def main(directory):
    with open(os.path.join(directory, "summary.json")) as f:
        cases = json.load(f)["cases"]
    fig, ax = plt.subplots(figsize=(7, 5))
    for name, c in cases.items():
        ax.loglog(c["seconds"], c["error"], "o-", label=name)
    ax.set_xlabel("run time (setup + assembly + solve) [s]")
    ax.set_ylabel("error (relative)")
    ax.set_title("forcechain verify: error against run time")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    save(fig, os.path.join(directory, "error_vs_time.png"))
    fig, ax = plt.subplots(figsize=(7, 5))
    for name, c in cases.items():
        if c.get("varied") in ("refinements", "bond_length"):
            ax.loglog(c["cell_size"], c["error"], "o-", label=name)
    ax.set_xlabel("h: FEM cell size or lattice bond length [m]")
    ax.set_ylabel("error (relative)")
    ax.set_title("forcechain verify: error against resolution")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    save(fig, os.path.join(directory, "error_vs_h.png"))


if __name__ == "__main__":
    main(sys.argv[1])
