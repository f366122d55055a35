#!/usr/bin/python3
"""Figures for benchmarks/run: run time against error (one curve per mode and mesh), the
convergence history of ||delta||^2 per iteration (like the paper's Fig. 7), and time against
face count with the fitted exponents. Usage: plot.py results.json OUT_DIR"""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

results = json.loads(Path(sys.argv[1]).read_text())
out = Path(sys.argv[2])
out.mkdir(parents=True, exist_ok=True)
cases = [c for c in results["cases"] if "runs" in c]
styles = {"default": "-o", "paper": "--s"}


def seconds(r):
    """CPU seconds of solve + flatten where recorded (wall time on a shared machine includes waiting)."""
    return r.get("solve_plus_flatten_cpu_seconds", r["solve_plus_flatten_seconds"])


def measured(case, mode):
    return [r for r in case["runs"] if r["mode"] == mode and not r.get("from_history") and "solve_seconds" in r]


# 1. Run time against error: E_theta_max (developability) and E_L, per mode, per mesh and size.
fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
for ax, error in zip(axes, ["E_theta_max", "E_L"]):
    for mode in ["default", "paper"]:
        for case in cases:
            rows = measured(case, mode)
            pts = [(seconds(r), r[error]) for r in rows if r.get(error) is not None]
            if not pts:
                continue
            pts.sort()
            ax.plot([p[0] for p in pts], [max(p[1], 1e-17) for p in pts], styles[mode],
                    label=f"{mode}, {case['mesh']} {case['faces']}", markersize=4)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("solve + flatten time (CPU s)")
    ax.set_ylabel(error)
    ax.grid(True, which="both", alpha=0.3)
axes[0].legend(fontsize=6, ncol=2)
fig.suptitle("Run time against error (each point a tolerance, 1e-3 ... 1e-12)")
fig.tight_layout()
fig.savefig(out / "time_vs_error.svg")

# 2. Convergence history, like the paper's Fig. 7: ||delta||^2 per iteration.
fig, ax = plt.subplots(figsize=(6.5, 4.5))
for mode in ["default", "paper"]:
    for case in cases:
        rows = measured(case, mode)
        if not rows:
            continue
        tight = min(rows, key=lambda r: r["tolerance"])
        h = [it[0] for it in tight.get("history", []) if it[0] is not None]
        if h:
            ax.plot(range(1, len(h) + 1), [max(x, 1e-30) for x in h], styles[mode][:-1] if len(h) > 30 else styles[mode],
                    label=f"{mode}, {case['mesh']} {case['faces']}", markersize=3)
ax.axhline(1e-12, color="gray", linewidth=0.8, linestyle=":")
ax.set_yscale("log")
ax.set_xlabel("iteration")
ax.set_ylabel("||delta||^2")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=6)
ax.set_title("Convergence history (paper Fig. 7)")
fig.tight_layout()
fig.savefig(out / "convergence.svg")

# 3. Cost growth: time against faces, with the fitted exponents.
fig, ax = plt.subplots(figsize=(6.5, 4.5))
tightest = min(results["settings"]["tolerances"])
meshes = sorted({c["mesh"] for c in cases})
for mesh in meshes:
    for mode in ["default", "paper"]:
        pts = sorted((c["faces"], seconds(r)) for c in cases if c["mesh"] == mesh
                     for r in measured(c, mode) if r["tolerance"] == tightest)
        if pts:
            fit = results.get("time_exponents", {}).get(mesh, {}).get(mode, {})
            k = fit.get("solve_plus_flatten_cpu", fit.get("solve_plus_flatten"))
            ax.plot(*zip(*pts), styles[mode], label=f"{mode}, {mesh}" + (f" (n^{k:.2f})" if k else ""), markersize=4)
    pts = sorted((c["faces"], c["lscm"].get("cpu_seconds_lscm", c["lscm"].get("seconds"))) for c in cases
                 if c["mesh"] == mesh and "seconds" in c.get("lscm", {}))
    if pts:
        k = results.get("time_exponents", {}).get(mesh, {}).get("lscm")
        ax.plot(*zip(*pts), ":^", label=f"CGAL LSCM, {mesh}" + (f" (n^{k:.2f})" if k else ""), markersize=4)
ax.set_xscale("log")
ax.set_yscale("log")
ax.set_xlabel("faces")
ax.set_ylabel("seconds")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=6)
ax.set_title(f"Cost growth (tolerance {tightest:g})")
fig.tight_layout()
fig.savefig(out / "time_vs_faces.svg")
print(f"figures: {out / 'time_vs_error.svg'}, {out / 'convergence.svg'}, {out / 'time_vs_faces.svg'}")
