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
# # The optimal microburst escape against pitch, dive and altitude guidance
#
# From the moment the F-factor alarm fires, what is the highest minimum altitude any pilot could
# keep? `windshear.optimal.escape` answers it on the same symbolic 6-DOF airliner and microburst
# (eqs. 17-20) the simulator flies: full thrust, the elevator driven at rates within its actuator
# limits, the strategies' own wings-level lateral loops, and alpha at most the 15 deg of the
# strategies' stall prevention.
# The optimum knows the whole wind field in advance, so it is a bound, not a procedure.

# %%
from windshear.guidance.figures import headless_pyplot
from windshear.optimal.figures import escape_figure
from windshear.optimal.strategy_benchmark import escape_benchmark

plt = headless_pyplot()
result = escape_benchmark(microburst=(2.0, 2.0, 2000.0, -1500.0, 0.0), h_c=40.0, intervals=100)
print(f"escape at {result['t_escape_s']:.2f} s; optimal h_min {result['h_min_opt_m']:.1f} m "
      f"({result['iterations']} iterations, {result['solve_time_s']:.1f} s); "
      f"between nodes {result['h_min_between_nodes_m']:.1f} m")
for name, entry in result["strategies"].items():
    print(f"{name:>8s}: {entry['h_min_m']:5.1f} m alone, {entry['h_min_mean_pilot_m']:5.1f} m with "
          f"the mean pilot; regret {entry['regret_m']:.1f} / {entry['regret_mean_pilot_m']:.1f} m")

# %%
escape_figure("optimal_escape.png", result)
from IPython.display import Image  # noqa: E402

Image("optimal_escape.png")

# %% [markdown]
# ## Where the altitude goes
# The optimum gives up about 43 m by 17 s and then holds about 90 m until 48 s, touching its
# minimum several times (a Chebyshev optimum meets its bound more than once). Through the
# downdraft and the tailwind it rides the alpha limit (about 33 s to 42 s), and it climbs only
# once out of the shear: only the minimum counts. Pitch guidance climbs early, to 140 m, and
# then loses more than 100 m in the tailwind and downdraft: the early climb Miele's optimal
# trajectories warn against. Dive and altitude guidance descend on purpose towards their
# h_c = 40 m. Over sampled
# encounters the regret distribution is in the README (`windshear optimal regret`).
#
# ## Mesh check
# Halving the number of intervals moves the optimum by a fraction of a metre:

# %%
coarse = escape_benchmark(intervals=50)
print(f"50 intervals: {coarse['h_min_opt_m']:.2f} m, 100 intervals: {result['h_min_opt_m']:.2f} m")
