"""Optimal escapes (CasADi Opti + IPOPT): the benchmark for the guidance strategies.

Builds on :mod:`windshear.symbolic` (and on the others only to compare).
"""
