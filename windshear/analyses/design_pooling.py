"""Designs of several independent design seeds, each checked on its own validation seed, pooled.

Each replicate runs the whole procedure of :mod:`windshear.analyses.design` (choose on the
design seed's encounters, check on the validation seed's), so the replicates are independent
draws of what the procedure delivers. Pooled over them:

- each out-of-sample paired difference, design minus a strategy, adds its discordant counts
  (:func:`windshear.montecarlo.pairing.pooled_paired`): the expected advantage of the designed
  escape, with the heterogeneity of the replicates' differences (the replicates choose different
  designs, so a heterogeneity here may be the designs' and not only sampling's);
- the out-of-sample objective adds its escapes (Clopper-Pearson limits);
- the optimism of selection and every chosen parameter get their mean with Student's t interval
  over the replicates (how far apart the choices fall).
"""

from __future__ import annotations

from windshear.montecarlo.heterogeneity import binomial_moments, homogeneity_test
from windshear.montecarlo.pairing import pooled_paired, pooled_text
from windshear.montecarlo.statistics import clopper_pearson, mean_interval


def pooled_design(results: list[dict], confidence: float = 0.95) -> dict:
    """The replicates of a design pooled (module docstring).

    Parameters
    ----------
    results : list of dict
        design.json of each replicate (one design seed and validation seed each).
    confidence : float
        Two-sided level of every interval.

    Returns
    -------
    dict
        ``replicates``, ``design_seeds``, ``validation_seeds``, ``out_of_sample`` (``p``, ``ci``,
        ``n``, ``heterogeneity``), ``vs`` (case -> pooled paired difference), ``optimism`` and
        ``parameters`` (each a :func:`~windshear.montecarlo.statistics.mean_interval`).
    """
    outside = [r["out_of_sample"]["design"] for r in results]
    events = [round(o["p"] * o["n"]) for o in outside]
    n = sum(o["n"] for o in outside)
    names = list(results[0]["out_of_sample"]["vs"])
    return {
        "replicates": len(results),
        "design_seeds": [r["seed"] for r in results],
        "validation_seeds": [r["out_of_sample"]["seed"] for r in results],
        "out_of_sample": {"p": sum(events) / n, "ci": list(clopper_pearson(sum(events), n,
                                                                          confidence)),
                          "n": n, "heterogeneity": homogeneity_test(*zip(*[
                              binomial_moments(k, o["n"]) for k, o in zip(events, outside)]))},
        "vs": {name: pooled_paired([r["out_of_sample"]["vs"][name] for r in results], confidence)
               for name in names},
        "optimism": mean_interval([r["optimism"] for r in results], confidence),
        "parameters": {name: mean_interval([r["design"][name] for r in results], confidence)
                       for name in results[0]["design"]},
    }


def pooled_design_markdown(results: list[dict]) -> str:
    """docs/design.md's pooled table: the out-of-sample objective and each paired difference,
    design minus strategy, pooled over the replicates (``*``: the interval excludes 0 and the
    exact McNemar test agrees), with the heterogeneity p of the replicates.

    Parameters
    ----------
    results : list of dict
        design.json of each replicate.

    Returns
    -------
    str
        A Markdown table.
    """
    pooled = pooled_design(results)
    outside = pooled["out_of_sample"]
    lines = [f"| out of sample, {pooled['replicates']} replicates pooled | difference [95 %] "
             f"(heterogeneity p) |", "|---|---|",
             f"| the design's P(crash) | {outside['p']:.3f} [{outside['ci'][0]:.3f}, "
             f"{outside['ci'][1]:.3f}] (n {outside['n']}; het. p "
             f"{outside['heterogeneity']['p']:.2f}) |"]
    lines.extend(f"| design - {name} | {pooled_text(value)} |"
                 for name, value in pooled["vs"].items())
    optimism = pooled["optimism"]
    lines.append(f"| optimism of selection (in minus out of sample; mean, t interval) | "
                 f"{optimism['mean']:+.3f} [{optimism['ci'][0]:+.3f}, {optimism['ci'][1]:+.3f}] |")
    for name, value in pooled["parameters"].items():
        lines.append(f"| chosen {name} (mean, t interval over the replicates) | "
                     f"{value['mean']:.1f} [{value['ci'][0]:.1f}, {value['ci'][1]:.1f}] |")
    return "\n".join(lines)


__all__ = ["pooled_design", "pooled_design_markdown"]
