#!/usr/bin/env python3
"""The feasible RIKC solution space of the crank task (Sec. 4.6, Fig. 4.10b), from bbplan's outputs.

usage: ch4_figures.py RESULTS_DIR FIGURES_DIR

RESULTS_DIR holds `crank_gamma2_surface/surface.csv` (bbplan surface); each feasible self-motion
path is drawn over (t, tip orientation), the kinematic self-motion parameter of the 3R-VSA
(Sec. 4.2.2). Needs numpy and matplotlib.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(results, figures):
    path = os.path.join(results, "crank_gamma2_surface", "surface.csv")
    if not os.path.exists(path):
        sys.exit(f"ch4_figures: {path} is missing: run scripts/reproduce first")
    with open(path) as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["t"]) for r in rows])
    phi = np.array([float(r["qp1"]) + float(r["qp2"]) + float(r["qp3"]) for r in rows])
    phi = (phi + np.pi) % (2 * np.pi) - np.pi
    qc = np.array([[float(r[f"qc{i}"]) for i in (1, 2, 3)] for r in rows])
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    sc = ax[0].scatter(t, phi, c=np.log10(qc.min(axis=1)), s=3, cmap="viridis")
    ax[0].set_xlabel("t")
    ax[0].set_ylabel("tip orientation qp1 + qp2 + qp3 (rad)")
    ax[0].set_title("feasible self-motion paths")
    plt.colorbar(sc, ax=ax[0], label="log10 of the smallest joint compliance")
    os.makedirs(figures, exist_ok=True)
    with open(os.path.join(results, "crank_gamma2_surface", "summary.json")) as f:
        import json

        s = json.load(f)
    ax[1].step([p["t"] for p in s["per_time"]], [p["paths"] for p in s["per_time"]], where="mid")
    ax[1].set_xlabel("t")
    ax[1].set_ylabel("feasible self-motion paths found")
    fig.suptitle("Fig. 4.10b: crank, gamma = 2 (3R-VSA, compliance limits [0.001, 10])")
    fig.tight_layout()
    out = os.path.join(figures, "fig4_10b_crank_gamma2_solution_space.png")
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
