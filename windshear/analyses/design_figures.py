"""The figure of an escape design: the objective over the design space, and the design against
the strategies on fresh encounters."""

from __future__ import annotations

import numpy as np

from windshear.symbolic.plotting import headless_pyplot

__all__ = ["draw_design"]


def draw_design(result: dict):
    """Draw ``design.json``'s content in two panels.

    Left: every candidate in the plane of the first two parameters, its in-sample objective as
    the colour (the noise of each is its interval, about +-1.96 sqrt(p (1 - p) / n)), the chosen
    design starred. Right: out of sample, the design's P(crash) and each strategy's with 95 %
    limits, on the same fresh encounters.

    Parameters
    ----------
    result : dict
        :func:`windshear.analyses.design.run_design`'s result.

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = headless_pyplot()
    fig, (space, versus) = plt.subplots(1, 2, figsize=(10.4, 4.2))
    names = list(result["problem"]["parameters"])[:2]
    points = np.array([[e["values"][n] for n in names] for e in result["evaluations"]])
    p = np.array([e["p"] for e in result["evaluations"]])
    dots = space.scatter(points[:, 0], points[:, 1], c=p, cmap="viridis_r", s=36, edgecolor="k",
                         lw=0.4)
    space.plot(*[result["design"][n] for n in names], "*", color="tab:red", ms=16,
               label="chosen design")
    fig.colorbar(dots, ax=space, label=f"in-sample {result['problem']['objective']}")
    space.set_xlabel(names[0])
    space.set_ylabel(names[1])
    n = result["evaluations"][0].get("n", 0)
    space.set_title(f"{len(p)} candidates, n = {n} escapes each (seed {result['seed']})",
                    fontsize=9)
    space.legend(frameon=False, fontsize=8)
    _versus_panel(versus, result["out_of_sample"])
    fig.tight_layout()
    return fig


def _versus_panel(ax, block: dict) -> None:
    """P(crash) with 95 % limits of the design and of each strategy, out of sample."""
    from windshear.montecarlo.statistics import clopper_pearson

    names = list(block["trade"])
    p = np.array([block["trade"][k]["p_crash"] for k in names])
    n = [block["trade"][k]["n"] for k in names]
    # the case's own limits (t over scramblings under RQMC); results before 0.12 have none
    limits = np.array([block["trade"][k].get("p_crash_ci") or clopper_pearson(int(round(pk * nk)), nk)
                       for k, pk, nk in zip(names, p, n)])
    ys = np.arange(len(names))
    designed = np.array([k == "design" for k in names])
    for chosen, colour in ((designed, "tab:red"), (~designed, "k")):
        ax.errorbar(p[chosen], ys[chosen], xerr=[(p - limits[:, 0])[chosen],
                                                 (limits[:, 1] - p)[chosen]],
                    fmt="o", color=colour, ms=4, capsize=2, lw=0.8)
    ax.set_yticks(ys, names, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel("P(crash), 95 % limits")
    ax.set_title(f"out of sample: seed {block['seed']}, {block['samples']} fresh encounters",
                 fontsize=9)
    ax.grid(alpha=0.3)
