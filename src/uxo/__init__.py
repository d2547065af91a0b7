"""The UXO disposal agent: its knowledge, its words, its body, its world, its command.

Its knowledge is ``agent.snepslog``, its words ``lexicon.toml``, its body :mod:`uxo.body`, its world
:mod:`uxo.world`, and the ``uxo`` command is :mod:`uxo.mission` and :mod:`uxo.cli`.
"""
