"""The figures of a robustness study: P(crash) against h_c per strategy, a panel per variant."""

from __future__ import annotations

from windshear.symbolic.plotting import headless_pyplot

__all__ = ["STRATEGY_STYLE", "robustness_figure_name", "robustness_figure_names",
           "draw_robustness"]

STRATEGY_STYLE = {"pitch": ("tab:blue", "s"), "dive": ("tab:green", "o"),
                  "altitude": ("tab:red", "^")}


def robustness_figure_name(pilot: bool) -> str:
    """The file of the figure of one pilot setting.

    Parameters
    ----------
    pilot : bool
        With the pilot or without.

    Returns
    -------
    str
        ``robustness_pilot.png`` or ``robustness_no_pilot.png``.
    """
    return f"robustness_{'pilot' if pilot else 'no_pilot'}.png"


def robustness_figure_names(summary: dict) -> list:
    """The figures of ``robustness.json``'s content: one per pilot setting it flies, with the
    pilot first.

    Parameters
    ----------
    summary : dict
        :func:`windshear.analyses.robustness.run_robustness`'s result.

    Returns
    -------
    list of str
    """
    return [robustness_figure_name(pilot)
            for pilot in sorted({c["pilot"] for c in summary["variants"][0]["cases"]},
                                reverse=True)]


def draw_robustness(summary: dict, pilot: bool, columns: int = 4):
    """Draw ``robustness.json``'s content for one pilot setting like the paper's Figs. 5 and 7:
    a panel per variant, P(crash) of each strategy against h_c with its 95 % limits (pitch
    guidance, which has no h_c, as a line and a band).

    Parameters
    ----------
    summary : dict
        :func:`windshear.analyses.robustness.run_robustness`'s result.
    pilot : bool
        With the pilot (``robustness_pilot.png``) or without (``robustness_no_pilot.png``).
    columns : int
        Panels per row.

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = headless_pyplot()
    variants = summary["variants"]
    n_cols = min(columns, len(variants))
    n_rows = -(-len(variants) // n_cols)
    fig, axes = plt.subplots(n_rows, n_cols, sharex=True, sharey=True, squeeze=False,
                             figsize=(2.6 * n_cols + 0.4, 2.3 * n_rows + 0.7))
    for k, variant in enumerate(variants):
        ax = axes[k // n_cols][k % n_cols]
        _panel(ax, [c for c in variant["cases"] if c["pilot"] == pilot])
        ax.set_title(variant["variant"], fontsize=8)
        if k % n_cols == 0:
            ax.set_ylabel("P(crash)", fontsize=8)
        if k // n_cols == n_rows - 1 or k + n_cols >= len(variants):
            ax.set_xlabel("h_c (m)", fontsize=8)
    for k in range(len(variants), n_rows * n_cols):
        axes[k // n_cols][k % n_cols].set_visible(False)
    axes[0][0].set_ylim(bottom=0.0)
    axes[0][0].legend(fontsize=7, frameon=False)
    fig.suptitle(f"{'With the pilot' if pilot else 'Without the pilot'}: P(crash) under each "
                 f"model variant ({summary['samples']} samples each, common random numbers; "
                 f"95 % Clopper-Pearson)", fontsize=9)
    fig.tight_layout()
    return fig


def _panel(ax, cases: list[dict]) -> None:
    heights = sorted({c["h_c_m"] for c in cases if c["h_c_m"] is not None})
    for strategy, (colour, marker) in STRATEGY_STYLE.items():
        mine = [c for c in cases if c["strategy"] == strategy]
        if not mine:
            continue
        if mine[0]["h_c_m"] is None:
            ax.axhspan(*mine[0]["p_crash_ci"], color=colour, alpha=0.15, lw=0)
            ax.axhline(mine[0]["p_crash"], color=colour, lw=1, label=strategy)
            continue
        mine.sort(key=lambda c: c["h_c_m"])
        p = [c["p_crash"] for c in mine]
        ax.errorbar(heights, p, yerr=[[v - c["p_crash_ci"][0] for v, c in zip(p, mine)],
                                      [c["p_crash_ci"][1] - v for v, c in zip(p, mine)]],
                    color=colour, marker=marker, ms=3, lw=1, capsize=1.5, label=strategy)
    ax.grid(alpha=0.3)
    ax.tick_params(labelsize=7)
