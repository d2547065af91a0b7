"""The SNePSLOG commands as lark reduces them: each becomes a :class:`~.state.Pending` command."""

from __future__ import annotations

import re
from typing import Any

from lark import Token, Transformer

from sneps.terms import Term

from .common import load_parts, set_mode_frames
from .state import Pending, _brief, _name_of, _unquote, _whole, state

__all__ = ["CommandCallbacks"]


class CommandCallbacks(Transformer[Token, Any]):
    """The callbacks of the grammar's command rules.

    The terms' callbacks are :class:`~.builder.Builder`'s.
    """

    def _command(
        self, kind: str, term: Term | None, name: str | None = None,
        slots: tuple[str, ...] = (), arg: str | None = None,
    ) -> None:
        st = state()
        st.pending.append(
            Pending(kind, term, name, slots, st.last2, st.last1, arg, tuple(st.built))
        )
        st.built.clear()

    def assert_cmd(self, c: list[Any]) -> None:
        self._command("assert", c[0])

    def assert_forward(self, c: list[Any]) -> None:
        self._command("assert-forward", c[0])

    def ask(self, c: list[Any]) -> None:
        self._command("ask", c[0])

    def ask_noinfer(self, c: list[Any]) -> None:
        self._command("ask-noinfer", c[0])

    def perform(self, c: list[Any]) -> None:
        self._command("perform", c[1])

    def clearkb(self, c: list[Any]) -> None:
        self._command("clearkb", None)

    def clear_infer(self, c: list[Any]) -> None:
        self._command("clear-infer", None)

    def set_mode(self, c: list[Any]) -> None:
        mode = str(c[0].value)
        set_mode_frames(state().arities, mode)  # what follows is read in the new mode
        self._command("set-mode", None, name=mode)

    def list_asserted_wffs(self, c: list[Any]) -> None:
        self._command("list-asserted-wffs", None)

    def list_wffs(self, c: list[Any]) -> None:
        self._command("list-wffs", None)

    def define_frame(self, c: list[Any]) -> None:
        st = state()
        name_tok: Token = c[1]
        # the relations as written (not read as symbols of the knowledge base: a frame's
        # relation prints in its own command's case)
        slots = tuple(st.text[t.start_pos:t.end_pos] for t in c[2:] if t.type == "ID")
        gloss = next((_unquote(t.value) for t in c[2:] if t.type == "STRING"), None)
        name = _name_of(name_tok)
        if not slots:
            rpar = next(t for t in c if t.type == "RPAR")
            raise st.error_at(
                rpar, f"define-frame {name} needs at least one slot (the first names the function)"
            )
        st.arities[name] = len(slots) - 1
        self._command("define-frame", None, name=name, slots=slots, arg=gloss)

    # ---- begin: SNePS 2.8 commands of issue 15 (sneps-commands) ----

    def cend(self, c: list[Any]) -> Token:
        tok: Token = c[0]
        return tok

    def punct(self, c: list[Any]) -> Token:
        tok: Token = c[0]
        return tok

    def lisp_escape(self, c: list[Any]) -> None:
        tok: Token = c[0]
        st = state()
        esc = st.escapes.get(tok.start_pos or 0)
        self._command("lisp", None, name=esc.marker if esc is not None else "^")

    def simple_cmd(self, c: list[Any]) -> None:
        self._command(str(c[0].value), None)

    def trace_cmd(self, c: list[Any]) -> None:
        words = tuple(_name_of(t) for t in c[1:] if t.type in ("ID", "QID"))
        self._command(str(c[0].value), None, slots=words)

    def term_listing(self, c: list[Any]) -> None:
        term = next((t for t in c[1:] if isinstance(t, Term)), None)
        self._command(str(c[0].value), term)

    def undefine_frame(self, c: list[Any]) -> None:
        st = state()
        name = _name_of(c[1])
        st.arities.pop(name, None)
        self._command("undefine-frame", None, name=name)

    def list_asserted_in(self, c: list[Any]) -> None:
        self._command("list-asserted-wffs", None, name=_name_of(c[1]))

    def ask_cmd(self, c: list[Any]) -> None:
        kw: Token = c[0]
        limits = ()
        if len(c) > 2 and c[2].type == "QLIMIT":
            limits = tuple(re.findall(r"[0-9]+", c[2].value))
        kind = "ask-pos" if kw.type == "ASK" else str(kw.value)
        self._command(kind, c[1], slots=limits)

    def ask_limited(self, c: list[Any]) -> None:
        tok: Token = c[1]
        limits = tuple(re.findall(r"[0-9]+", tok.value))
        st = state()
        for n in limits:
            _whole(st, tok, "a question's limit", n)
        self._command("ask", c[0], slots=limits)

    def activate(self, c: list[Any]) -> None:
        self._command("activate", c[1])

    def activate_forward(self, c: list[Any]) -> None:
        self._command("activate!", c[1])

    def load_cmd(self, c: list[Any]) -> None:
        tok: Token = c[0]
        kw, path, quoted, pause = load_parts(tok.value)
        if not quoted and path.endswith(".") and len(path) > 1:
            path = path[:-1]  # `load file.` : the command's own full stop
        if not path:
            raise state().error_at(tok, f"{kw} needs a file")
        self._command(kw, None, name=pause, arg=path)

    def demo_menu(self, c: list[Any]) -> None:
        self._command("demo", None)

    def set_mode_arg(self, c: list[Any]) -> None:
        flag: Token = c[1]
        if flag.value.lower() not in ("t", "nil"):
            raise state().error_at(flag, f"set-mode-3 takes t or nil, not {_brief(flag.value)}")
        set_mode_frames(state().arities, "set-mode-3")
        self._command("set-mode", None, name="set-mode-3", arg=flag.value.lower())

    def attach_primaction(self, c: list[Any]) -> None:
        st = state()
        names = [t for t in c[1:] if t.type in ("ID", "QID")]
        if len(names) % 2:
            raise st.error_at(
                names[-1], "attach-primaction takes pairs: an act name, then its function"
            )
        self._command("attach-primaction", None, slots=tuple(_name_of(t) for t in names))

    # ---- end: issue 15 ----

    # ---- contexts and belief revision (SNeBR): begin

    def _word(self, c: list[Any], i: int) -> str | None:
        toks = [x for x in c if isinstance(x, Token) and x.type in ("ID", "QID", "BRARG")]
        return _name_of(toks[i]) if len(toks) > i else None

    def _ctx_terms(self, c: list[Any]) -> Term | None:
        return next((x for x in c if isinstance(x, Term)), None)

    def br_mode(self, c: list[Any]) -> None:
        self._command("br-mode", None, name=self._word(c, 0))

    def br_tie_mode(self, c: list[Any]) -> None:
        self._command("br-tie-mode", None, name=self._word(c, 0))

    def set_order(self, c: list[Any]) -> None:
        self._command("set-order", None, name=self._word(c, 0))

    def set_context(self, c: list[Any]) -> None:
        self._command("set-context", self._ctx_terms(c), name=self._word(c, 0))

    def set_default_context(self, c: list[Any]) -> None:
        self._command("set-default-context", None, name=self._word(c, 0))

    def add_to_context(self, c: list[Any]) -> None:
        self._command("add-to-context", self._ctx_terms(c), name=self._word(c, 0))

    def remove_from_context(self, c: list[Any]) -> None:
        self._command("remove-from-context", self._ctx_terms(c), name=self._word(c, 0))

    def list_contexts(self, c: list[Any]) -> None:
        self._command("list-contexts", None)

    def describe_context(self, c: list[Any]) -> None:
        self._command("describe-context", None, name=self._word(c, 0))

    def reply(self, c: list[Any]) -> None:
        self._command("reply", None, name=str(c[0].value))

    # ---- contexts and belief revision (SNeBR): end
