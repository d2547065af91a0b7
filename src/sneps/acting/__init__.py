"""Acting: SNeRE and the paper's prioritized acting.

- :mod:`sneps.acting.executive`: the executive (Σ, Q, Π, modalities, PFI, p-do-all);
- :mod:`sneps.acting.priority`: Definitions 4.1 to 4.4 (top acts, the rest, expansion);
- :mod:`sneps.acting.scripted`: a scripted body in simulated time, for tests.
"""

from .executive import Body, Executive, Why

__all__ = ["Body", "Executive", "Why"]
