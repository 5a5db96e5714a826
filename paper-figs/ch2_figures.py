#!/usr/bin/env python3
"""Figures 2.5-2.10 of the thesis, drawn from bbplan's own outputs.

usage: ch2_figures.py RESULTS_DIR FIGURES_DIR

RESULTS_DIR holds one folder per Ch. 2 experiment (summary.json and path.csv written by
`bbplan instantaneous`); the figures are written to FIGURES_DIR as PNG files. Needs numpy and
matplotlib (Debian: apt-get install python3-numpy python3-matplotlib).
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Ellipse  # noqa: E402

PHI_C_RANGE = (0.0, np.pi / 2)  # VSA actuator limits (Sec. 2.5.2)

FIGURES = [
    ("ch2_3r_vsa_push", "fig2_5_3r_push", "Fig. 2.5: 3R-VSA, start q0a (push)"),
    ("ch2_3r_vsa_pull", "fig2_6_3r_pull", "Fig. 2.6: 3R-VSA, start q0b (pull)"),
    ("ch2_5r_particle_actuator", "fig2_7_5r_particle_actuator", "Fig. 2.7: 5R-VSA, particle task, actuator norm"),
    ("ch2_5r_general_actuator", "fig2_8_5r_general_actuator", "Fig. 2.8: 5R-VSA, general task, actuator norm"),
    ("ch2_5r_general_joint", "fig2_9_5r_general_joint", "Fig. 2.9: 5R-VSA, general task, joint norm"),
]


def read_run(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(folder, "path.csv")) as f:
        rows = list(csv.DictReader(f))
    columns = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}
    return summary, columns


def joint_positions(links, angles):
    """Base, joints and tip of a planar chain with relative angles."""
    s = np.cumsum(angles)
    steps = np.stack([links * np.cos(s), links * np.sin(s)], axis=1)
    return np.vstack([[0.0, 0.0], np.cumsum(steps, axis=0)])


def interpolate(columns, key, t):
    return np.interp(t, columns["t"], columns[key])


def stroboscopic(ax, summary, c, snapshots):
    links = np.array(summary["config"]["robot"]["links"], dtype=float)
    n = len(links)
    cmap = plt.get_cmap("viridis")
    norm = matplotlib.colors.Normalize(*PHI_C_RANGE)
    ax.plot(c["f_x"], c["f_y"], color="0.6", lw=1, zorder=1)
    t_end = c["t"][-1]
    for k, t in enumerate(np.linspace(0.0, t_end, snapshots)):
        angles = np.array([interpolate(c, f"qp{i + 1}", t) for i in range(n)])
        phic = np.array([interpolate(c, f"phic{i + 1}", t) for i in range(n)])
        p = joint_positions(links, angles)
        ax.plot(p[:, 0], p[:, 1], "-", color="0.2", lw=1.5, zorder=2)
        ax.scatter(p[1:-1, 0], p[1:-1, 1], c=cmap(norm(phic[1:])), s=40, edgecolors="k", zorder=3)
        # joint 1 does not translate: its compliance actuator is the circle below the base
        ax.scatter([-0.05 + 0.1 * k / max(snapshots - 1, 1)], [-0.08], c=[cmap(norm(phic[0]))], s=40,
                   edgecolors="k", zorder=3)
        cxx = [interpolate(c, key, t) for key in ("f_C11", "f_C12", "f_C22")]
        cmat = np.array([[cxx[0], cxx[1]], [cxx[1], cxx[2]]])
        w, v = np.linalg.eigh(cmat)
        angle = np.degrees(np.arctan2(v[1, 1], v[0, 1]))
        ax.add_patch(Ellipse(p[-1], 2 * w[1], 2 * w[0], angle=angle, fill=False, color="tab:red", lw=1, zorder=4))
    ax.scatter([0], [0], marker="s", color="k", s=30)
    ax.set_aspect("equal")
    ax.set_xlabel("x / L")
    ax.set_ylabel("y / L")
    sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
    plt.colorbar(sm, ax=ax, label=r"$\phi_c$ (rad)", shrink=0.8)


def actuator_profiles(ax_p, ax_c, summary, c):
    n = len(summary["config"]["robot"]["links"])
    for i in range(n):
        ax_p.plot(c["t"], c[f"phip{i + 1}"], label=rf"$\phi_{{p{i + 1}}}$")
        ax_c.plot(c["t"], c[f"phic{i + 1}"], label=rf"$\phi_{{c{i + 1}}}$")
    for e in summary["events"]:
        ax_c.axvline(e["t"], color="0.5", ls=":", lw=1)
    ax_c.axhline(PHI_C_RANGE[0], color="k", lw=0.5)
    ax_c.axhline(PHI_C_RANGE[1], color="k", lw=0.5)
    ax_p.set_ylabel("kinematic actuator (rad)")
    ax_c.set_ylabel("compliance actuator (rad)")
    ax_c.set_xlabel("t")
    ax_p.legend(fontsize=7, ncol=2)
    ax_c.legend(fontsize=7, ncol=2)


def main(results, figures):
    os.makedirs(figures, exist_ok=True)
    written = []
    for run, name, title in FIGURES:
        folder = os.path.join(results, run)
        if not os.path.exists(os.path.join(folder, "summary.json")):
            sys.exit(f"ch2_figures: {folder}/summary.json is missing: run the Ch. 2 experiments first")
        summary, c = read_run(folder)
        fig = plt.figure(figsize=(11, 4.5))
        grid = fig.add_gridspec(2, 2, width_ratios=[1.3, 1])
        stroboscopic(fig.add_subplot(grid[:, 0]), summary, c, snapshots=5)
        actuator_profiles(fig.add_subplot(grid[0, 1]), fig.add_subplot(grid[1, 1]), summary, c)
        status = summary["status"] if summary["status"] == "completed" else f"terminated at t = {summary['t_end']:.3f}"
        fig.suptitle(f"{title} ({status})")
        fig.tight_layout()
        out = os.path.join(figures, name + ".png")
        fig.savefig(out, dpi=120)
        plt.close(fig)
        written.append(out)
        if run == "ch2_5r_general_joint":
            fig, ax = plt.subplots(figsize=(6, 3.5))
            ax.semilogy(c["t"], c["cond"])
            for e in summary["events"]:
                ax.axvline(e["t"], color="0.5", ls=":", lw=1)
            ax.set_xlabel("t")
            ax.set_ylabel("cond(J)")
            ax.set_title("Fig. 2.10: condition number of the total Jacobian (5R, joint norm)")
            fig.tight_layout()
            out = os.path.join(figures, "fig2_10_5r_condition.png")
            fig.savefig(out, dpi=120)
            plt.close(fig)
            written.append(out)
    for w in written:
        print(w)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
