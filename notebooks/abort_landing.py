# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
#       jupytext_version: 1.19.8
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # The abort-landing benchmark: windshear's optimal control checked on the literature's problem
#
# Before the optimal-control module is trusted on our 6-DOF airliner, it solves the classic
# problem of Miele, Wang & Melvin (1987) and Bulirsch, Montrone & Pesch (1991): a Boeing 727
# (point mass) aborts a landing in a windshear of intensity $k$ and maximises its minimum
# altitude over 40 s. Units are the sources' (ft, ft/s, rad).
#
# The method: direct multiple shooting (RK4, two steps per interval), an epigraph variable
# $h_{low}$ with $h(t_i) \ge h_{low}$ at every node, IPOPT through CasADi's Opti
# (`windshear.optimal.problem.MaxMinAltitudeProblem`).

# %%
from windshear.guidance.figures import headless_pyplot
from windshear.optimal.abort_landing import solve_abort_landing
from windshear.optimal.abort_landing_pitch_law import simulate_pitch_attitude_law

plt = headless_pyplot()
optimum = solve_abort_landing(k=1.0, intervals=100)
optimum.as_dict()

# %% [markdown]
# `h_min_between_nodes_ft` re-integrates the optimal control ten times finer: the epigraph only
# constrains the nodes, and this shows the aircraft does not dip between them.
#
# The simple law the optimum is compared with: hold 15 deg of pitch attitude (alpha commanded to
# 15 deg minus gamma), within the 3 deg/s rate limit and alpha_max = 17.2 deg.

# %%
law = simulate_pitch_attitude_law(k=1.0)
print(f"optimal h_min {optimum.h_min_ft:.1f} ft, 15 deg pitch law {law['h_min_ft']:.1f} ft")

# %%
import numpy as np  # noqa: E402

figure, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
top.plot(optimum.time_s, optimum.states[1], label="optimal")
top.plot(law["time_s"], law["states"][1], label="15 deg pitch law")
top.set_ylabel("altitude (ft)")
top.legend()
bottom.plot(optimum.time_s, np.degrees(optimum.states[4]))
bottom.plot(law["time_s"], np.degrees(law["states"][4]))
bottom.set_ylabel("alpha (deg)")
bottom.set_xlabel("time (s)")
figure.tight_layout()

# %% [markdown]
# The optimum first *lowers* alpha a little and lets the aircraft sink to about 502 ft by
# 12 s, keeping its energy through the change from headwind to tailwind; it then raises alpha
# gradually, rides alpha_max from about 16 s to 26 s through the downdraft and tailwind, and
# touches its minimum a second time at 26 s (a Chebyshev optimum typically meets its bound more
# than once). The pitch law raises alpha at once, climbs early, and has nothing left when the
# tailwind arrives.
#
# ## Intensity and mesh
# A stronger wind lowers the optimum; halving the intervals changes it by less than a foot.
# (The full table for k = 0.9 ... 1.25 is in docs/optimal.md, from
# `examples/abort_landing_table.py`.)

# %%
for k in (0.9, 1.1):
    coarse, fine = (solve_abort_landing(k, intervals=n) for n in (50, 100))
    print(f"k = {k}: h_min {coarse.h_min_ft:.1f} ft (50 intervals), {fine.h_min_ft:.1f} ft "
          f"(100), pitch law {simulate_pitch_attitude_law(k)['h_min_ft']:.1f} ft")
