"""Monte Carlo over pilots and microbursts: sampling, batch runs, statistics, figures.

Builds on :mod:`windshear.symbolic` and :mod:`windshear.guidance`.
"""
