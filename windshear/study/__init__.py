"""What a study is made of, shared by the Monte Carlo and the optimal-escape studies.

Its configuration (:mod:`~windshear.study.config`) and the distributions and index-keyed
samples it draws (:mod:`~windshear.study.distributions`, :mod:`~windshear.study.sampling`); the
folder that holds its pieces (:mod:`~windshear.study.plan`, :mod:`~windshear.study.files`); Ctrl-C
handling (:mod:`~windshear.study.interrupt`) and progress (:mod:`~windshear.study.progress`).
Builds on :mod:`windshear.symbolic` and :mod:`windshear.guidance`; :mod:`windshear.montecarlo` and
:mod:`windshear.optimal` both build on it and never on each other.
"""
