"""Figure of the hold-gain identification: the posterior over the grid, per seed and pooled."""

from __future__ import annotations

import numpy as np

from windshear.symbolic.plotting import headless_pyplot

__all__ = ["draw_gain_posterior"]


def _posterior_map(ax, identification: dict, grid_pi: list, grid_d: list, title: str):
    weights = np.full((len(grid_d), len(grid_pi)), np.nan)
    for row in identification["candidates"]:
        weights[grid_d.index(row["scale_d"]), grid_pi.index(row["scale_pi"])] = row["posterior"]
    image = ax.imshow(weights, origin="lower", cmap="Greys", aspect="auto", vmin=0.0,
                      vmax=max(float(np.nanmax(weights)), 1e-12))
    ax.set_xticks(range(len(grid_pi)), [f"{s:g}" for s in grid_pi])
    ax.set_yticks(range(len(grid_d)), [f"{s:g}" for s in grid_d])
    ax.set_xlabel("s_pi (K_ph and K_ih scale)")
    for c in identification["consistent"]:
        ax.plot(grid_pi.index(c["scale_pi"]), grid_d.index(c["scale_d"]), "o", mfc="none",
                color="tab:red", ms=9)
    chosen = identification["chosen"]
    ax.plot(grid_pi.index(chosen["scale_pi"]), grid_d.index(chosen["scale_d"]), "*",
            color="tab:red", ms=13)
    ax.set_title(title, fontsize=9)
    return image


def draw_gain_posterior(result: dict):
    """The posterior of the hold-gain scales on each seed and pooled; circles: the 95 % credible
    set, star: the most probable candidate.

    Parameters
    ----------
    result : dict
        :func:`windshear.analyses.calibration_study.run_calibration`'s result.

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = headless_pyplot()
    panels = [(r["identification"], f"seed {r['seed']}, n = {result['samples_per_seed']}")
              for r in result["per_seed"]]
    panels.append((result["pooled"], f"pooled, n = {result['samples_per_seed'] * len(panels)}"))
    fig, axes = plt.subplots(1, len(panels), figsize=(3.2 * len(panels), 3.3), squeeze=False)
    for ax, (identification, title) in zip(axes[0], panels):
        image = _posterior_map(ax, identification, result["grid_pi"], result["grid_d"], title)
    axes[0][0].set_ylabel("s_d (K_dh scale)")
    fig.colorbar(image, ax=axes[0][-1], label="posterior")
    fig.tight_layout()
    return fig
