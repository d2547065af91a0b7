"""The UXO disposal agent: its knowledge (``agent.snepslog``), its words (``lexicon.toml``),
its body (:mod:`uxo.body`), its world (:mod:`uxo.world`), and the ``uxo`` command
(:mod:`uxo.mission`, :mod:`uxo.cli`).
"""
