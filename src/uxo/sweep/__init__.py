"""``uxo sweep``: the agent over many generated worlds, on this machine or a Ray cluster.

- :mod:`uxo.sweep.spec`: the spec of ranges (TOML) the worlds are drawn from;
- :mod:`uxo.sweep.worlds`: drawing world ``i`` of a seed, and writing it as a scenario;
- :mod:`uxo.sweep.runner`: running one world with some knowledge, and what the run gives;
- :mod:`uxo.sweep.backends`: local processes or Ray, results streamed as they finish;
- :mod:`uxo.sweep.results`: the results file (JSON Lines), resuming, the CSV;
- :mod:`uxo.sweep.stats`: confidence intervals and the A/B test;
- :mod:`uxo.sweep.report`: the summary tables, the plot, the reproducers;
- :mod:`uxo.sweep.command`: the ``uxo sweep`` command.

``docs/sweeps.md`` is the user's guide.
"""
