"""SNePSLOG, the logical language of SNePS 2.8: parsing text into commands and terms.

>>> from sneps.snepslog import parse, parse_term
>>> [c.kind for c in parse("Man(socrates). all(x)(Man(x) => Mortal(x)). Mortal(socrates)?")]
['assert', 'assert', 'ask']
>>> str(parse_term("all(x)(Man(x) => Mortal(x))"))
'all(x)(Man(x) => Mortal(x))'
"""

from sneps.snepslog.parser import COMMAND_KINDS, Command, parse, parse_term

__all__ = ["COMMAND_KINDS", "Command", "parse", "parse_term"]
