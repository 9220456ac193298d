"""Homotopy in the wind intensity: when a cold start fails, walk up from a weaker wind.

Optimal windshear problems are hard from a cold start at full intensity (a third-order state
constraint, bang-bang and singular arcs; Bulirsch, Montrone & Pesch 1991). At a weak wind the
optimum is near the cold guess; each converged solution then warm-starts the next, stronger one.
"""

from __future__ import annotations

from windshear.optimal.problem import SolverFailure

__all__ = ["solve_with_homotopy"]


def solve_with_homotopy(solve, target: float, start: float, max_halvings: int = 4):
    """Solve at ``target`` intensity, falling back on a continuation from ``start``.

    Parameters
    ----------
    solve : callable
        ``solve(intensity, guess) -> OptimalSolution``; ``guess`` is None for a cold start, else
        ``(states, controls)`` of the previous solution. Raises SolverFailure on failure.
    target, start : float
        Intensity wanted, and where the continuation begins (its cold start must succeed).
    max_halvings : int
        A failed continuation step is retried at half the increment, at most this many times.

    Returns
    -------
    (OptimalSolution, list of dict)
        The solution at ``target`` and the path: one record per solve (intensity, status,
        iterations, solve_time_s, warm).
    """
    path = []

    def attempt(intensity, guess):
        try:
            solution = solve(intensity, guess)
        except SolverFailure as failure:
            path.append({"intensity": intensity, "status": failure.status,
                         "iterations": failure.iterations, "solve_time_s": failure.solve_time_s,
                         "warm": guess is not None})
            return None
        path.append({"intensity": intensity, "status": solution.status,
                     "iterations": solution.iterations, "solve_time_s": solution.solve_time_s,
                     "warm": guess is not None})
        return solution

    solution = attempt(target, None)
    if solution is not None:
        return solution, path
    current = attempt(start, None)
    if current is None:
        raise SolverFailure(f"cold starts failed at {target:g} and at {start:g}",
                            sum(p["iterations"] for p in path),
                            sum(p["solve_time_s"] for p in path), None)
    level, increment, halvings = start, (target - start) / 2.0, 0
    while level != target:
        nxt = min(level + increment, target) if increment > 0 else max(level + increment, target)
        solution = attempt(nxt, (current.states, current.controls))
        if solution is None:
            halvings += 1
            if halvings > max_halvings:
                raise SolverFailure(f"continuation stalled at intensity {level:g}",
                                    sum(p["iterations"] for p in path),
                                    sum(p["solve_time_s"] for p in path), current)
            increment /= 2.0
            continue
        current, level = solution, nxt
    return current, path
