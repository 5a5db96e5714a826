#!/usr/bin/env python3
"""Solution spaces of the Ch. 3 tasks (Figs. 3.11-3.13), drawn from bbplan's own outputs.

usage: ch3_figures.py RESULTS_DIR FIGURES_DIR

RESULTS_DIR holds, per task N in 1..3, `taskN_surface/surface.csv` (bbplan surface) and
`taskN_path/path.csv` (bbplan instantaneous); the figures go to FIGURES_DIR. Needs numpy and
matplotlib (Debian: apt-get install python3-numpy python3-matplotlib).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

FIGURES = [
    (1, "fig3_11_task1_solution_space", "Fig. 3.11: Task 1 crosses one coregular value"),
    (2, "fig3_12_task2_solution_space", "Fig. 3.12: Task 2 crosses two coregular values"),
    (3, "fig3_13_task3_solution_space", "Fig. 3.13: Task 3 ends on coregular values in W-sheet 4"),
]


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def save(fig, figures, name):
    """Writes figures/name.png and prints its path."""
    fig.tight_layout()
    out = os.path.join(figures, name + ".png")
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(out)


def wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def main(results, figures):
    os.makedirs(figures, exist_ok=True)
    for n, name, title in FIGURES:
        surface_csv = os.path.join(results, f"task{n}_surface", "surface.csv")
        path_csv = os.path.join(results, f"task{n}_path", "path.csv")
        for p in (surface_csv, path_csv):
            if not os.path.exists(p):
                sys.exit(f"ch3_figures: {p} is missing: run scripts/reproduce first")
        s = read_csv(surface_csv)
        path = read_csv(path_csv)
        fig = plt.figure(figsize=(11, 4.5))
        ax = fig.add_subplot(1, 2, 1)
        sc = ax.scatter(wrap(s["q1"]), wrap(s["q3"]), c=s["t"], s=3, cmap="viridis")
        ax.plot(wrap(path["q1"]), wrap(path["q3"]), ".", color="tab:red", ms=2, label="instantaneous path")
        ax.set_xlabel("q1 (rad, mod 2 pi)")
        ax.set_ylabel("q3 (rad, mod 2 pi)")
        ax.set_title("top view: self-motion paths, coloured by t")
        ax.legend(loc="upper right", fontsize=7)
        plt.colorbar(sc, ax=ax, label="t")
        ax3 = fig.add_subplot(1, 2, 2, projection="3d")
        ax3.scatter(wrap(s["q1"]), wrap(s["q3"]), s["t"], c=s["t"], s=2, cmap="viridis")
        ax3.plot(wrap(path["q1"]), wrap(path["q3"]), path["t"], ".", color="tab:red", ms=1.5)
        ax3.set_xlabel("q1")
        ax3.set_ylabel("q3")
        ax3.set_zlabel("t")
        ax3.set_title("trimetric view")
        fig.suptitle(title)
        save(fig, figures, name)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
