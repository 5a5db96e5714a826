#!/usr/bin/env python3
"""The feasible RIKC solution space of the crank task (Sec. 4.6, Fig. 4.10b), from bbplan's outputs.

usage: ch4_figures.py RESULTS_DIR FIGURES_DIR

RESULTS_DIR holds `crank_gamma2_surface/surface.csv` (bbplan surface); each feasible self-motion
path is drawn over (t, tip orientation), the kinematic self-motion parameter of the 3R-VSA
(Sec. 4.2.2). From `crank_gamma{2,10}_manifolds/` (bbplan manifolds) Figs. 4.10b and 4.11b: the
closed-form surface, its alignments and coregular values, the deformed cycle of
`crank_gamma2_deformed/` and every locally optimal cycle of `crank_gamma2_solve/` (bbplan solve
--every-class; for gamma = 10 the local optima of the routes its bounds did not cull,
`crank_gamma10_solve/`), and Figs. 4.10a and 4.11a, the bb-roadmaps. Needs numpy and matplotlib.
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


def rikc_solution_space(results, figures, name, gamma, figure, deformed=None, solved=None):
    """Figs. 4.10b / 4.11b: the sampled feasible surface over (t, psi), elbow up and down, coloured
    RGB = phi_c / phi_c,max, white where infeasible; the twist alignments dashed; the coregular
    values: a filled circle at a feasible singularity, a triangle where only q(psi_c) is feasible,
    an open circle where neither is; the cycle deformed from one initial path, and every locally
    optimal cycle of `bbplan solve --every-class` with its cost (the global one in black)."""
    folder = os.path.join(results, name)
    path = os.path.join(folder, "surface.csv")
    if not os.path.exists(path):
        sys.exit(f"ch4_figures: {path} is missing: run scripts/reproduce first")
    with open(os.path.join(folder, "summary.json")) as f:
        import json

        s = json.load(f)
    times, n_psi = s["surface"]["times"], s["surface"]["psi_samples"]
    c0, xi = 0.001, 5.86
    phi_max = np.pi / 2
    images = {e: np.ones((n_psi, times, 3)) for e in ("up", "down")}
    with open(path) as f:
        for r in csv.DictReader(f):
            k = int(round(float(r["t"]) * (times - 1)))
            j = int(np.floor((float(r["psi"]) + np.pi) / (2 * np.pi) * n_psi)) % n_psi
            qc = np.array([float(r[f"qc{i}"]) for i in (1, 2, 3)])
            images[r["elbow"]][j, k] = np.clip(np.log(qc / c0) / xi / phi_max, 0.0, 1.0)
    align = {}
    with open(os.path.join(folder, "alignments.csv")) as f:
        for r in csv.DictReader(f):
            align.setdefault((r["elbow"], r["alignment"]), []).append((float(r["t"]), float(r["psi"])))
    fig, axes = plt.subplots(1, 2, figsize=(13, 5), sharey=True)
    for ax, elbow in zip(axes, ("up", "down")):
        ax.imshow(images[elbow], origin="lower", aspect="auto", extent=(0, 1, -np.pi, np.pi), interpolation="nearest")
        for (e, a), pts in align.items():
            if e != elbow:
                continue
            pts = np.array(pts)
            psi = pts[:, 1]
            jumps = np.where(np.abs(np.diff(psi)) > np.pi)[0] + 1  # wrapped at +-pi
            for seg_t, seg_p in zip(np.split(pts[:, 0], jumps), np.split(psi, jumps)):
                ax.plot(seg_t, seg_p, "k--", lw=0.8)
            ax.annotate(a, (pts[len(pts) // 2, 0], pts[len(pts) // 2, 1]), fontsize=8)
        for v in s["coregular_values"]:
            if v["elbow"] != elbow:
                continue
            psi = (v["psi"] + np.pi) % (2 * np.pi) - np.pi
            lo, hi = v["psi_c_range"]
            if v["feasible"]:
                ax.plot(v["t"], psi, "ko", ms=6)
            elif lo < hi:
                ax.plot(v["t"], psi, "k^", ms=6)
            else:
                ax.plot(v["t"], psi, "o", mfc="none", mec="k", ms=6)
        if deformed and os.path.exists(os.path.join(results, deformed, "path.csv")):
            with open(os.path.join(results, deformed, "path.csv")) as f:
                rows = list(csv.DictReader(f))
            with open(os.path.join(results, deformed, "summary.json")) as f:
                cost = json.load(f)["cost"]
            q2 = np.array([float(r["qp2"]) for r in rows])
            if (elbow == "up") == (np.median(np.sin(q2)) < 0):
                t = np.array([float(r["t"]) for r in rows])
                psi = np.array([float(r["qp1"]) + float(r["qp2"]) + float(r["qp3"]) for r in rows])
                psi = (psi + np.pi) % (2 * np.pi) - np.pi
                jumps = np.where(np.abs(np.diff(psi)) > np.pi)[0] + 1
                for seg_t, seg_p in zip(np.split(t, jumps), np.split(psi, jumps)):
                    ax.plot(seg_t, seg_p, "k-", lw=2.5)
                ax.annotate(f"{cost:.4f}", (t[len(t) // 2], psi[len(psi) // 2]), fontsize=10, weight="bold",
                            xytext=(5, 5), textcoords="offset points")
        # every locally optimal cycle of the Ch. 4 solve (--every-class), the global one thickest
        if solved and os.path.exists(os.path.join(results, solved, "summary.json")):
            with open(os.path.join(results, solved, "summary.json")) as f:
                optima = json.load(f)["local_optima"]
            for k, o in enumerate(optima[:20]):
                path = os.path.join(results, solved, f"optimum_{k + 1}.csv")
                if o["elbow"] != elbow or not os.path.exists(path):
                    continue
                with open(path) as f:
                    rows = list(csv.DictReader(f))
                t = np.array([float(r["t"]) for r in rows])
                psi = np.array([float(r["qp1"]) + float(r["qp2"]) + float(r["qp3"]) for r in rows])
                psi = (psi + np.pi) % (2 * np.pi) - np.pi
                jumps = np.where(np.abs(np.diff(psi)) > np.pi)[0] + 1
                best = k < 2 and abs(o["cost"] - optima[0]["cost"]) <= 1e-6 * optima[0]["cost"]
                for seg_t, seg_p in zip(np.split(t, jumps), np.split(psi, jumps)):
                    ax.plot(seg_t, seg_p, "-", color="k" if best else "0.35", lw=2.0 if best else 1.2)
                m = len(t) // 3
                ax.annotate(f"{o['cost']:.3f}", (t[m], psi[m]), fontsize=8, weight="bold" if best else "normal",
                            xytext=(4, -10), textcoords="offset points")
        c = s["sampled_classes"]
        ax.set_title(f"elbow {elbow}: {c[f'routes_elbow_{elbow}']:.0f} classes, "
                     f"{c.get(f'cyclic_routes_elbow_{elbow}', 0):.0f} cyclic")
        ax.set_xlabel("t")
    axes[0].set_ylabel("tip orientation psi = qp1 + qp2 + qp3 (rad)")
    fig.suptitle(f"Fig. {figure}b: crank, gamma = {gamma}: feasible RIKC surface, RGB = phi_c / phi_c,max "
                 "(black dots: feasible singularities, triangles: feasible q(psi_c) only)")
    fig.tight_layout()
    os.makedirs(figures, exist_ok=True)
    out = os.path.join(figures, f"fig{figure.replace('.', '_')}b_crank_gamma{gamma}_rikc_surface.png")
    fig.savefig(out, dpi=120)
    print(out)


def bb_roadmap(results, figures, name, gamma, figure):
    """Figs. 4.10a / 4.11a: the bb-roadmap of the elbow-up pose (bbplan manifolds' summary.json,
    the same graph as its roadmap.dot): nodes at their task time, on the lane of the manifold their
    path is on (1-4), white start and terminal nodes, black singularity branches, grey joint-limit
    branches, circled crosses at premature terminations; edges that cross an alignment at a C_f
    are dashed."""
    path = os.path.join(results, name, "summary.json")
    if not os.path.exists(path):
        sys.exit(f"ch4_figures: {path} is missing: run scripts/reproduce first")
    import json

    with open(path) as f:
        r = json.load(f)["roadmap"]
    nodes = {n["label"]: n for n in r["nodes"] if n["elbow"] == "up"}
    seen = {}
    pos = {}
    for label, n in nodes.items():
        lane = n["manifold_after"] or n["manifold_before"]
        key = (round(n["t"], 6), lane)
        k = seen.get(key, 0)
        seen[key] = k + 1
        pos[label] = (n["t"], lane + 0.18 * k)
    fig, ax = plt.subplots(figsize=(11, 4.5))
    for e in r["edges"]:
        if e["from"] not in pos or e["to"] not in pos:
            continue
        (x0, y0), (x1, y1) = pos[e["from"]], pos[e["to"]]
        ax.annotate("", xy=(x1, y1), xytext=(x0, y0),
                    arrowprops=dict(arrowstyle="->", lw=0.8, color="0.3", linestyle="--" if e["crossings_at"] else "-",
                                    shrinkA=6, shrinkB=6))
    style = {"start": ("white", "o"), "terminal": ("white", "o"), "singularity branch": ("black", "o"),
             "joint-limit branch": ("0.6", "o"), "premature termination": ("white", "X")}
    for label, n in nodes.items():
        colour, marker = style[n["kind"]]
        x, y = pos[label]
        ax.scatter([x], [y], s=110, c=colour, marker=marker, edgecolors="black", zorder=3)
        ax.annotate(label, (x, y), textcoords="offset points", xytext=(0, 8), ha="center", fontsize=7)
    ax.set_xlabel("t")
    ax.set_ylabel("identification number of the path's manifold")
    ax.set_yticks([1, 2, 3, 4])
    ax.set_xlim(-0.05, 1.05)
    title = f"Fig. {figure}a: bb-roadmap, crank gamma = {gamma}, elbow up: {r['routes_elbow_up']:.0f} routes"
    if "cyclic_routes_elbow_up" in r:
        title += f", {r['cyclic_routes_elbow_up']:.0f} cyclic"
    ax.set_title(title + ("" if r["agrees_with_sampled_classes"] else " (NOT the sampled classes)"))
    fig.tight_layout()
    os.makedirs(figures, exist_ok=True)
    out = os.path.join(figures, f"fig{figure.replace('.', '_')}a_crank_gamma{gamma}_bb_roadmap.png")
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
    rikc_solution_space(sys.argv[1], sys.argv[2], "crank_gamma2_manifolds", 2, "4.10", "crank_gamma2_deformed",
                        "crank_gamma2_solve")
    rikc_solution_space(sys.argv[1], sys.argv[2], "crank_gamma10_manifolds", 10, "4.11", None, "crank_gamma10_solve")
    bb_roadmap(sys.argv[1], sys.argv[2], "crank_gamma2_manifolds", 2, "4.10")
    bb_roadmap(sys.argv[1], sys.argv[2], "crank_gamma10_manifolds", 10, "4.11")
