"""Figures of the hold-gain identification: P(crash) against the gain scale, and the misfit map."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from windshear.symbolic.plotting import headless_pyplot


def gain_sweep_figure(result: dict, path) -> Path:
    """P(crash) of altitude guidance against the gain scale (s_pi = s_d, the grid's diagonal),
    with and without the pilot, beside pitch and dive guidance (which no hold gain changes).

    Parameters
    ----------
    result : dict
        :func:`windshear.montecarlo.calibration.run_calibration`'s result.
    path : str or pathlib.Path
        Image file to write.
    """
    plt = headless_pyplot()
    diagonal = sorted((r for r in result["records"] if r["scale_pi"] == r["scale_d"]),
                      key=lambda r: r["scale_pi"])
    if not diagonal:
        raise ValueError("the gain sweep figure needs grid points with scale_pi = scale_d")
    scales = [r["scale_pi"] for r in diagonal]
    fig, axes = plt.subplots(1, 2, figsize=(10.0, 3.8))
    ax = axes[0]
    for h_c, style in zip(sorted(diagonal[0]["pilot"], key=float), ("-", "--", ":")):
        ax.plot(scales, [r["pilot"][h_c]["p_crash"] for r in diagonal], style, marker="o",
                color="k", ms=4, label=f"altitude h_c = {h_c} m, pilot")
    for h_c, style in (("30", "-"), ("100", ":")):
        ax.plot(scales, [r["no_pilot"][h_c]["p_crash"] for r in diagonal], style, marker="s",
                color="0.55", ms=4, label=f"altitude h_c = {h_c} m, no pilot")
    gain_free = result.get("gain_free_crash", {})
    for name, style in (("pitch", "-."), ("dive_40", (0, (5, 2, 1, 2)))):
        if name in gain_free:
            ax.axhline(gain_free[name], ls=style, color="tab:blue", lw=1,
                       label=f"{name.replace('_', ' h_c = ')} (no hold), pilot")
    ax.set_xscale("log", base=2)
    ax.set_xticks(scales, [f"{s:g}" for s in scales])
    ax.set_xlabel("hold-gain scale (all three gains x scale)")
    ax.set_ylabel("P(crash)")
    ax.set_ylim(bottom=0.0)
    ax.grid(alpha=0.3)
    ax.legend(frameon=False, fontsize=7)
    ax.set_title(f"n = {result['samples']} microbursts and pilots per point", fontsize=9)

    ax = axes[1]
    grid_pi, grid_d = result["grid_pi"], result["grid_d"]
    totals = np.full((len(grid_d), len(grid_pi)), np.nan)
    for r in result["records"]:
        totals[grid_d.index(r["scale_d"]), grid_pi.index(r["scale_pi"])] = r["misfit"]["total"]
    image = ax.imshow(np.log10(totals), origin="lower", cmap="Greys", aspect="auto")
    ax.set_xticks(range(len(grid_pi)), [f"{s:g}" for s in grid_pi])
    ax.set_yticks(range(len(grid_d)), [f"{s:g}" for s in grid_d])
    ax.set_xlabel("s_pi (K_ph and K_ih scale)")
    ax.set_ylabel("s_d (K_dh scale)")
    chosen = result["identification"]["chosen"]
    for c in result["identification"]["consistent"]:
        ax.plot(grid_pi.index(c["scale_pi"]), grid_d.index(c["scale_d"]), "o", mfc="none",
                color="tab:red", ms=9)
    ax.plot(grid_pi.index(chosen["scale_pi"]), grid_d.index(chosen["scale_d"]), "*",
            color="tab:red", ms=14, label="chosen")
    ax.legend(frameon=True, fontsize=7, loc="lower left")
    ax.set_title("log10 misfit; circles: consistent with the targets", fontsize=9)
    fig.colorbar(image, ax=ax)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path
