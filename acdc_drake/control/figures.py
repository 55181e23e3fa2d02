"""PNG figures of flights: planned vs flown paths, errors, rotor thrusts."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from acdc_drake.control.flight import FlightResult  # noqa: E402
from acdc_drake.core.figures import save_figure  # noqa: E402

COLORS = {"ideal": "tab:blue", "hardware": "tab:red"}


def _label(ax, xlabel: str, ylabel: str, title: str, **legend) -> None:
    """Axis labels, title and a legend (`legend`: its keyword arguments)."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(**legend)


def plot_flights(flights: list[FlightResult], path: Path, title: str = "") -> Path:
    """Plan vs each flight: top-down path, altitude, position error to the
    plan over time, and every rotor's thrust against its limits."""
    ref = flights[0].reference
    t_plan = np.linspace(ref.t_start, ref.t_end, 800)
    p_plan = ref.position(t_plan)
    fig, axes = plt.subplots(2, 2, figsize=(12, 9))
    ax = axes[0, 0]
    ax.plot(p_plan[:, 0], p_plan[:, 1], "k--", lw=2, label="plan")
    for f in flights:
        ax.plot(f.positions[:, 0], f.positions[:, 1], color=COLORS.get(f.label), lw=1.2, label=f.label)
    ax.set_aspect("equal")
    _label(ax, "x [m]", "y [m]", "top-down", loc="best")
    ax = axes[0, 1]
    ax.plot(t_plan - ref.t_start, p_plan[:, 2], "k--", lw=2, label="plan")
    for f in flights:
        ax.plot(f.times, f.positions[:, 2], color=COLORS.get(f.label), lw=1.2, label=f.label)
    _label(ax, "t [s]", "z [m]", "altitude", loc="best")
    ax = axes[1, 0]
    for f in flights:
        err = np.linalg.norm(f.positions - ref.position(ref.t_start + f.times), axis=1)
        ax.plot(f.times, 100 * err, color=COLORS.get(f.label), label=f"{f.label} to plan")
    if len(flights) == 2:
        n = min(len(flights[0].times), len(flights[1].times))
        d = np.linalg.norm(flights[0].positions[:n] - flights[1].positions[:n], axis=1)
        ax.plot(flights[0].times[:n], 100 * d, color="tab:purple", ls=":", label="ideal vs hardware")
    ax.axvline(ref.duration, color="gray", lw=0.8, ls="--")
    _label(ax, "t [s]", "position error [cm]", "tracking error (plan ends at dashed line)", loc="best")
    ax = axes[1, 1]
    for f in flights:
        style = "-" if f.label == "hardware" else "--"
        for i in range(4):
            ax.plot(f.times, f.rotor_thrusts[:, i], style, lw=0.9, label=f"{f.label} rotor {i}")
    v = flights[0].vehicle
    ax.axhline(v.rotor_thrust_max_n, color="k", lw=1.5)
    ax.axhline(v.rotor_thrust_min_n, color="k", lw=1.5)
    _label(ax, "t [s]", "rotor thrust [N]", "rotor thrusts and limits (black)", loc="best", fontsize=6, ncol=2)
    fig.suptitle(title)
    return save_figure(fig, path, dpi=110)


def plot_hil_summary(rows: list[dict], path: Path) -> Path:
    """Bar chart like the paper's HIL figure: RMSE to the plan of the ideal
    and hardware-like flights, and their difference, per trajectory."""
    names = [r["trajectory"] for r in rows]
    x = np.arange(len(names))
    fig, ax = plt.subplots(figsize=(10, 4.5))
    ax.bar(x - 0.27, [100 * r["ideal"]["rmse_m"] for r in rows], 0.27, label="ideal sim vs plan", color=COLORS["ideal"])
    ax.bar(x, [100 * r["hardware"]["rmse_m"] for r in rows], 0.27, label="hardware-like vs plan", color=COLORS["hardware"])
    ax.bar(x + 0.27, [100 * r["sim_vs_hardware"]["rms_m"] for r in rows], 0.27, label="ideal vs hardware-like", color="tab:purple")
    ax.axhline(5.0, color="k", ls="--", lw=1, label="indoor target 5 cm")
    ax.set_xticks(x, names, rotation=15)
    ax.set_ylabel("RMS position difference [cm]")
    ax.set_yscale("log")
    ax.legend()
    ax.set_title("MPCC: simulation vs hardware-like flights")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)
