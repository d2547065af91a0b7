"""SNePS: a knowledge representation, reasoning and acting system, in Python.

The public API is the names listed in ``__all__`` below; each is importable from ``sneps``
itself (``from sneps import Reasoner, Executive, Agent``) and from the module that defines
it. What is public is documented, typed and kept working; anything else may change.

The layers, each in one place:

- :mod:`sneps.terms`: interned terms (the Uniqueness Principle) and their canonical form;
- :mod:`sneps.kb`: beliefs, hypotheses and derived beliefs with their support, indexes
  (:mod:`sneps.origins` their origin sets, :mod:`sneps.contexts` the contexts,
  :mod:`sneps.keys` the index keys); :mod:`sneps.snebr`: belief revision;
- :mod:`sneps.inference`: rules, connectives, quantifiers; forward and backward inference;
- :mod:`sneps.snepslog`: the SNePSLOG language (a lark grammar shipped as package data);
- :mod:`sneps.acting`: SNeRE and the paper's prioritized acting (the executive);
- :mod:`sneps.english`: English commands in, English reports out, from a lexicon;
- :mod:`sneps.agent`: an agent runner (knowledge, lexicon and a body, told English);
- :mod:`sneps.simbody`: a base class for bodies acting in a SimPy world;
- :mod:`sneps.session`: running SNePSLOG commands; :mod:`sneps.cli`: the ``sneps`` command.

The names are loaded when first used, so ``import sneps`` costs little.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from . import terms as terms  # first: sneps.walks and sneps.terms import each other
from .errors import ActingError, InferenceError, SnepsError, SnepslogSyntaxError

if TYPE_CHECKING:
    from .acting.checks import check_knowledge
    from .acting.executive import Body, Executive, Why
    from .acting.scripted import ActScript, ScriptedBody
    from .agent import Agent, Task, load_knowledge
    from .english import Lexicon, Reporter, answer, understand
    from .inference import Reasoner
    from .kb import Justification, KnowledgeBase
    from .session import Session
    from .simbody import Act, ActFailed, SimBody
    from .snepslog import Command, parse, parse_term

_WHERE = {
    "Reasoner": ".inference",
    "Justification": ".kb",
    "KnowledgeBase": ".kb",
    "Command": ".snepslog",
    "parse": ".snepslog",
    "parse_term": ".snepslog",
    "Session": ".session",
    "Executive": ".acting.executive",
    "Body": ".acting.executive",
    "Why": ".acting.executive",
    "ScriptedBody": ".acting.scripted",
    "ActScript": ".acting.scripted",
    "check_knowledge": ".acting.checks",
    "Lexicon": ".english",
    "Reporter": ".english",
    "understand": ".english",
    "answer": ".english",
    "Agent": ".agent",
    "Task": ".agent",
    "load_knowledge": ".agent",
    "SimBody": ".simbody",
    "Act": ".simbody",
    "ActFailed": ".simbody",
}

__all__ = [
    "Act",
    "ActFailed",
    "ActScript",
    "ActingError",
    "Agent",
    "Body",
    "Command",
    "Executive",
    "InferenceError",
    "Justification",
    "KnowledgeBase",
    "Lexicon",
    "Reasoner",
    "Reporter",
    "ScriptedBody",
    "Session",
    "SimBody",
    "SnepsError",
    "SnepslogSyntaxError",
    "Task",
    "Why",
    "answer",
    "check_knowledge",
    "load_knowledge",
    "parse",
    "parse_term",
    "understand",
]
__version__ = "0.1.0"


def __getattr__(name: str) -> Any:
    """Load a public name from the module that defines it, the first time it is used."""
    where = _WHERE.get(name)
    if where is None:
        raise AttributeError(f"module 'sneps' has no attribute {name!r}")
    value = getattr(importlib.import_module(where, __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    """The public names and the module's own."""
    return sorted(set(globals()) | set(__all__))
