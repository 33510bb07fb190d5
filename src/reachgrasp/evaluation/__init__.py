"""reachgrasp.evaluation: the paper's studies, their metrics and reports.

* :mod:`~reachgrasp.evaluation.sweep`: scenes x methods x step counts x seeds, run through an
  executor (local processes or Ray) with maps and prepared scenes loaded once per worker;
* :mod:`~reachgrasp.evaluation.picks`: planning, plan attempts and lifts as sweep tasks;
* :mod:`~reachgrasp.evaluation.paper` and :mod:`~reachgrasp.evaluation.report`: Fig. 4,
  section V-B and Tables II/III in one run, and its report.md (``reachgrasp evaluate paper``).

The pick pipeline these studies run (:class:`~reachgrasp.picking.execution.Picker`) is the
package below, :mod:`reachgrasp.picking`.
"""
