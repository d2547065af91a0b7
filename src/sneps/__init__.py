"""SNePS: a knowledge representation, reasoning and acting system, in Python.

The layers, each in one place:

- :mod:`sneps.terms`: interned terms (the Uniqueness Principle) and their canonical form;
- :mod:`sneps.kb`: beliefs, hypotheses and derived beliefs with their support, indexes;
- :mod:`sneps.inference`: rules, connectives, quantifiers; forward and backward inference;
- :mod:`sneps.snepslog`: the SNePSLOG language (a lark grammar shipped as package data);
- :mod:`sneps.session`: running SNePSLOG commands; :mod:`sneps.cli`: the ``sneps`` command.
"""

from .errors import ActingError, InferenceError, SnepsError, SnepslogSyntaxError
from .inference import Reasoner
from .kb import Justification, KnowledgeBase

__all__ = [
    "ActingError",
    "InferenceError",
    "Justification",
    "KnowledgeBase",
    "Reasoner",
    "SnepsError",
    "SnepslogSyntaxError",
]
__version__ = "0.1.0"
