"""Optimal escapes (CasADi Opti + IPOPT): the benchmark for the guidance strategies.

Builds on :mod:`windshear.symbolic`, on :mod:`windshear.guidance` to compare with the
strategies, and on :mod:`windshear.study` for the regret study's samples and folder; never on
:mod:`windshear.montecarlo`.
"""
