"""The pilot model, the controllers, the escape strategies and the closed-loop simulator.

Builds on :mod:`windshear.symbolic` only.
"""
