"""The figure of a design sweep: P(crash) of every case against the swept value, 95 % limits."""

from __future__ import annotations

from windshear.symbolic.plotting import headless_pyplot

__all__ = ["draw_sweep"]


def draw_sweep(summary: dict):
    """Draw ``sweep.json``'s content: one line per case against the first axis (or the variant
    number when there are several axes); the base variant marked.

    Parameters
    ----------
    summary : dict
        :func:`windshear.analyses.sweep.run_sweep`'s result.

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = headless_pyplot()
    variants = summary["variants"]
    axes_names = list(summary["axes"])
    single = len(axes_names) == 1
    xs = [v["values"][axes_names[0]] if single else v["variant"] for v in variants]
    order = sorted(range(len(variants)), key=lambda k: xs[k])
    fig, ax = plt.subplots(figsize=(5.6, 4.0))
    for j, case in enumerate(variants[0]["cases"]):
        h_c = "" if case["h_c_m"] is None else f" {case['h_c_m']:g} m"
        label = f"{case['strategy']}{h_c}, {'pilot' if case['pilot'] else 'no pilot'}"
        x = [xs[k] for k in order]
        p = [variants[k]["cases"][j]["p_crash"] for k in order]
        low = [p[i] - variants[k]["cases"][j]["p_crash_ci"][0] for i, k in enumerate(order)]
        high = [variants[k]["cases"][j]["p_crash_ci"][1] - p[i] for i, k in enumerate(order)]
        ax.errorbar(x, p, yerr=[low, high], marker="o", ms=3, capsize=2, lw=1,
                    ls="-" if case["pilot"] else "--", label=label)
    ax.axvline(xs[0], color="0.6", lw=0.8, ls=":", label="base (the paper's setting)")
    ax.set_xlabel(axes_names[0] if single else "variant (sweep.json)")
    ax.set_ylabel("P(crash), 95 % Clopper-Pearson")
    ax.set_ylim(bottom=0.0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, frameon=False)
    ax.set_title(f"Design sweep ({summary['samples']} samples per variant, common random numbers)",
                 fontsize=9)
    fig.tight_layout()
    return fig
