"""reachgrasp.evaluation: the paper's studies, their metrics and reports.

* :mod:`~reachgrasp.evaluation.sweep`: scenes x methods x step counts x seeds, run through an
  executor (local processes or Ray) with maps and prepared scenes loaded once per worker.
"""
