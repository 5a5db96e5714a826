"""Figures of the bb-algorithm (Sec. 3.7) from bbplan's own outputs.

usage: ch3_bb_figures.py RESULTS_DIR FIGURES_DIR

RESULTS_DIR (out/ch3 of scripts/reproduce) holds task2_surface/surface.csv and task2_solve/
(bbplan solve with every class deformed: summary.json, optimum_N.csv) for Fig. 3.12's local optima,
task1_surface/ with task1_fixed_solve/ and periodic_circle_surface/ with periodic_circle_solve/ for
the optima with fixed and periodic ends;
when general_solve/ and general_multistart/ exist (scripts/reproduce) also the stroboscopic
comparison of Fig. 3.14, the cost rates of Fig. 3.15 and ch3_general_comparison.md (best cost,
seconds and classes of bb, multi-start and DP, with the time ratio).
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ch3_figures import read_csv, save, wrap  # noqa: E402

LINKS = np.array([0.4, 1 / 3, 4 / 15])
RHO = np.array([1.0, 0.6, 4 / 15])  # transmission ratios (3.15): W = diag(rho^2)


def cost_rate(p):
    q = np.c_[p["q1"], p["q2"], p["q3"]]
    t = p["t"]
    qd = np.gradient(q, t, axis=0)
    return 0.5 * np.sum((RHO**2) * qd**2, axis=1)


def optima_on_surface(results, figures, surface_dir, solve_dir, title, name, mark_ends=False):
    """The locally optimal paths of a solve (optimum_N.csv) over the solution surface in (q1, q3)."""
    surface = os.path.join(results, surface_dir, "surface.csv")
    summary = os.path.join(results, solve_dir, "summary.json")
    for p in (surface, summary):
        if not os.path.exists(p):
            sys.exit(f"ch3_bb_figures: {p} is missing: run scripts/reproduce first")
    s = read_csv(surface)
    optima = json.load(open(summary))["local_optima"]
    fig, ax = plt.subplots(figsize=(7, 5.5))
    ax.scatter(wrap(s["q1"]), wrap(s["q3"]), c="0.8", s=2)
    for i, o in enumerate(optima[:20]):
        p = read_csv(os.path.join(results, solve_dir, f"optimum_{i + 1}.csv"))
        line, = ax.plot(wrap(p["q1"]), wrap(p["q3"]), ".", ms=1.5, label=f"{o['cost']:.4f}  {o['route']}")
        if mark_ends:
            ax.plot(wrap(p["q1"][[0, -1]]), wrap(p["q3"][[0, -1]]), "ko", ms=4)
    ax.set_xlabel("q1 (rad, mod 2 pi)")
    ax.set_ylabel("q3 (rad, mod 2 pi)")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=6, markerscale=6, loc="lower left")
    save(fig, figures, name)


def task2_optima(results, figures):
    optima_on_surface(results, figures, "task2_surface", "task2_solve",
                      "Fig. 3.12: locally optimal paths of Task 2 (every class deformed)", "fig3_12_task2_local_optima")


def boundary_conditions(results, figures):
    """Fixed ends on Task 1 and periodic ends on a circle across d3 (Sec. 3.2.2)."""
    optima_on_surface(results, figures, "task1_surface", "task1_fixed_solve",
                      "Task 1 with fixed ends (black: q0, qf): the optima found", "ch3_task1_fixed_optima", mark_ends=True)
    optima_on_surface(results, figures, "periodic_circle_surface", "periodic_circle_solve",
                      "Periodic ends on a circle across d3: the locally optimal cycles found", "ch3_periodic_circle_optima")


def arm_points(q):
    s = np.cumsum(q)
    x = np.concatenate([[0], np.cumsum(LINKS * np.cos(s))])
    y = np.concatenate([[0], np.cumsum(LINKS * np.sin(s))])
    return x, y


def general(results, figures):
    runs = [("bb-algorithm", os.path.join(results, "general_solve")), ("multi-start", os.path.join(results, "general_multistart"))]
    if not all(os.path.exists(os.path.join(d, "best_path.csv")) for _, d in runs):
        print("ch3_bb_figures: no general_solve / general_multistart results (scripts/reproduce): Figs. 3.14-3.15 skipped")
        return
    paths = [(name, read_csv(os.path.join(d, "best_path.csv")), json.load(open(os.path.join(d, "summary.json")))) for name, d in runs]
    fig, axes = plt.subplots(2, 2, figsize=(10, 10))
    for col, (name, p, summ) in enumerate(paths):
        for row, (a, b) in enumerate([(0.0, 0.5), (0.5, 1.0)]):
            ax = axes[row][col]
            for t in np.linspace(a, b, 13):
                i = int(np.argmin(np.abs(p["t"] - t)))
                x, y = arm_points(np.array([p["q1"][i], p["q2"][i], p["q3"][i]]))
                ax.plot(x, y, "-", color=plt.cm.viridis((t - a) / (b - a)), lw=1)
            m = (p["t"] >= a) & (p["t"] <= b)
            tip = [arm_points(np.array([p["q1"][i], p["q2"][i], p["q3"][i]])) for i in np.where(m)[0][::5]]
            ax.plot([x[-1] for x, _ in tip], [y[-1] for _, y in tip], "k-", lw=0.8)
            ax.set_aspect("equal")
            ax.set_xlim(-1, 1)
            ax.set_ylim(-1, 1)
            ax.set_title(f"{name}, cost {summ['best_cost']:.3f}, t in [{a}, {b}]", fontsize=9)
    fig.suptitle("Fig. 3.14: best joint paths of the 12-crossing task")
    save(fig, figures, "fig3_14_general_stroboscopic")
    fig, ax = plt.subplots(figsize=(8, 4))
    for name, p, summ in paths:
        ax.plot(p["t"], cost_rate(p), label=f"{name} ({summ['best_cost']:.3f})")
    ax.set_xlabel("t")
    ax.set_ylabel("cost rate 1/2 qdot^T W qdot")
    ax.set_yscale("log")
    ax.legend()
    ax.set_title("Fig. 3.15: cost rates of the best paths")
    save(fig, figures, "fig3_15_general_cost_rates")
    comparison(results, figures)


def comparison(results, figures):
    """The table of the 12-crossing task's methods (best cost, seconds, classes), from the summaries."""
    rows = []
    for name, d in [("bb-algorithm", "general_solve"), ("multi-start", "general_multistart"), ("DP", "general_dp")]:
        f = os.path.join(results, d, "summary.json")
        if not os.path.exists(f):
            continue
        s = json.load(open(f))
        sec = s["seconds"]["total"] if isinstance(s["seconds"], dict) else s["seconds"]
        if name == "bb-algorithm":
            extra = (f"{s['homotopy_classes']} classes, {s['promising_classes']} promising by sub-task bounds, "
                     f"{s['promising_after_window_bounds']} after window bounds, {s['deformed_classes']} deformed, "
                     f"certified {s['certified']} (gap {s['gap']:.3g})")
        elif name == "multi-start":
            extra = f"{s['seeds']} seeds, {len(s['distinct_optima'])} distinct optima"
        else:
            extra = f"grid cost {s['grid_cost']:.4f}"
        rows.append((name, s["best_cost"], sec, extra))
    if not rows:
        return
    out = os.path.join(figures, "ch3_general_comparison.md")
    with open(out + ".tmp", "w") as f:
        f.write("| method | best cost | seconds | |\n|---|---|---|---|\n")
        for name, cost, sec, extra in rows:
            f.write(f"| {name} | {cost:.6f} | {sec:.1f} | {extra} |\n")
        times = {name: sec for name, _, sec, _ in rows}
        if "bb-algorithm" in times and "multi-start" in times:
            seeds = next(extra for name, _, _, extra in rows if name == "multi-start").split()[0]
            f.write(f"\nTime ratio bb-algorithm / multi-start with {seeds} seeds: {times['bb-algorithm'] / times['multi-start']:.2f}"
                    " (thesis: about 6 against 1000 seeds; BBPLAN_LONG=1 scripts/reproduce runs 1000)\n")
    os.replace(out + ".tmp", out)
    print(out)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    os.makedirs(sys.argv[2], exist_ok=True)
    task2_optima(sys.argv[1], sys.argv[2])
    boundary_conditions(sys.argv[1], sys.argv[2])
    general(sys.argv[1], sys.argv[2])
