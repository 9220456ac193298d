"""A study as one self-contained HTML page: the per-case table with its limits, the paper's
figures inline, the conclusions where given and the provenance, for a colleague who has no
windshear (``windshear mc report DIR --html FILE``, :meth:`StudyResult.to_html`).

The figures are embedded as base64 PNG data, so the page is one file that opens anywhere,
offline; nothing is fetched from the network.
"""

from __future__ import annotations

import base64
import html
import json
import tempfile
from pathlib import Path

__all__ = ["study_html", "case_rows"]

_STYLE = ("body{font-family:sans-serif;max-width:70em;margin:2em auto;color:#222}"
         "table{border-collapse:collapse;font-size:90%}td,th{border:1px solid #bbb;"
         "padding:0.2em 0.5em;text-align:right}th{background:#eee}"
         "img{max-width:48%;margin:0.5em 1%}pre{background:#f6f6f6;padding:0.5em;"
         "overflow-x:auto;font-size:80%}")


def _with_limits(value, interval) -> str:
    if value is None or interval is None:
        return "-"
    return f"{value:.3f} [{interval[0]:.3f}, {interval[1]:.3f}]"


def case_rows(cases: list) -> list:
    """The page's table: one row of text per case (P(crash), P(stall) and P(loss of control)
    each with its 95 % interval).

    Parameters
    ----------
    cases : list of dict
        Case summaries (:func:`windshear.montecarlo.report.case_summaries`).

    Returns
    -------
    list of dict
        Column heading to cell text, in column order.
    """
    rows = []
    for c in cases:
        rows.append({
            "strategy": c["strategy"],
            "h_c, m": "-" if c["h_c_m"] is None else f"{c['h_c_m']:g}",
            "pilot": "yes" if c["pilot"] else "no",
            "n": str(c["n"]),
            "P(crash) [95 %]": _with_limits(c.get("p_crash"), c.get("p_crash_ci")),
            "P(stall) [95 %]": _with_limits(c.get("p_stall"), c.get("p_stall_ci")),
            "P(LOC) [95 %]": _with_limits(c.get("p_loss_of_control"),
                                          c.get("p_loss_of_control_ci")),
            "no alarm": str(c["n_no_alarm"]),
            "excluded": str(c["n_failed"] + c["n_no_trim"]),
        })
    return rows


def _table(rows: list) -> str:
    if not rows:
        return "<p>No case.</p>"
    head = "".join(f"<th>{html.escape(k)}</th>" for k in rows[0])
    body = "".join("<tr>" + "".join(f"<td>{html.escape(v)}</td>" for v in row.values()) + "</tr>"
                   for row in rows)
    return f'<table id="cases"><tr>{head}</tr>{body}</table>'


def _figures(paths: list) -> str:
    parts = []
    for path in paths:
        data = base64.b64encode(Path(path).read_bytes()).decode("ascii")
        parts.append(f'<img alt="{html.escape(Path(path).stem)}" '
                     f'src="data:image/png;base64,{data}">')
    return "".join(parts)


def _conclusions(conclusions: dict | None) -> str:
    if not conclusions:
        return ""
    rows = [{"conclusion": f"({c['id']})", "statement": c.get("statement", ""),
             "verdict": c["pooled"]["verdict"] if "pooled" in c else c.get("verdict", "")}
            for c in conclusions["conclusions"]]
    return "<h2>The paper's conclusions</h2>" + _table(rows)


def _provenance(metadata: dict) -> str:
    keys = ("seed", "samples", "runs", "windshear_version", "git_commit", "model_fingerprint",
            "casadi_version", "backend", "estimator")
    rows = "".join(f"<tr><th>{k}</th><td>{html.escape(str(metadata.get(k)))}</td></tr>"
                   for k in keys if k in metadata)
    configuration = html.escape(json.dumps(metadata.get("configuration", {}), indent=1))
    return (f'<h2>Provenance</h2><table id="provenance">{rows}</table>'
            f"<h3>Configuration</h3><pre>{configuration}</pre>")


def study_html(samples_path, cases: list, metadata: dict, conclusions: dict | None = None) -> str:
    """The page of a study.

    Parameters
    ----------
    samples_path : str or pathlib.Path
        The study's samples.csv (the figures are drawn from it).
    cases : list of dict
        Its case summaries.
    metadata : dict
        Its metadata.json.
    conclusions : dict, optional
        ``mc conclusions``' result (conclusions.json) to show beside the cases.

    Returns
    -------
    str
        One HTML document, figures inline.
    """
    from windshear.montecarlo.figures import write_study_figures

    with tempfile.TemporaryDirectory() as folder:
        figures = _figures(write_study_figures(samples_path, folder, cases))
    title = (f"windshear study: {metadata.get('samples')} samples, seed {metadata.get('seed')}")
    return (f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8">'
            f"<title>{html.escape(title)}</title><style>{_STYLE}</style></head><body>"
            f"<h1>{html.escape(title)}</h1><h2>Cases</h2>{_table(case_rows(cases))}"
            f"<p>Limits: 95 % {html.escape(str(cases[0].get('interval', '')) if cases else '')}"
            f" intervals; every case flies the same microbursts and pilots.</p>"
            f"{_conclusions(conclusions)}<h2>Figures</h2>{figures}"
            f"{_provenance(metadata)}</body></html>")
