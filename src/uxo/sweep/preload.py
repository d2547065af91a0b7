"""The forkserver's preload: what every run of a sweep needs, loaded once before workers fork.

Imported by the process the local workers of a sweep are forked from, it loads what every
run needs (:func:`uxo.sweep.runner.warm`) once there, so that each worker forked from it
starts with it loaded instead of paying for it.

Importing this module does that work; nothing else imports it.
"""

from __future__ import annotations

from uxo.sweep.runner import warm

warm()
