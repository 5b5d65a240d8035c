"""The GLSL templates' preprocessing: ``${name}`` substitution, ``#include <chunk>`` and the
conditionals on a variant's defines, evaluated at assembly.

Defines
-------
template
    A template of ``lightmodel/glsl`` by name (read once).
expand
    A template with its names filled and its includes expanded.
evaluate
    A preprocessor condition (``defined``, ``!``, ``&&``, ``||``, comparisons, integers) on defines.
resolve
    The conditionals of a text that test only given names, evaluated: only the taken branches stay.
define_lines
    Defines as ``#define`` lines.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Collection, Mapping
from functools import cache
from pathlib import Path
from string import Template

__all__ = ["GLSL_DIR", "template", "expand", "evaluate", "resolve", "define_lines", "names"]

#: Where the templates are (``lightmodel/glsl``, beside this package).
GLSL_DIR = Path(__file__).resolve().parent.parent / "glsl"


@cache
def template(name: str) -> Template:
    """The template ``lightmodel/glsl/<name>.glsl``."""
    return Template((GLSL_DIR / f"{name}.glsl").read_text())


_DIRECTIVE = re.compile(r"^[ \t]*#[ \t]*(if|ifdef|ifndef|elif|else|endif)\b(.*)$")
_INCLUDE = re.compile(r"^[ \t]*#include <(\w+)>[ \t]*$", re.MULTILINE)
_TOKEN = re.compile(r"\s*(?:(\d+)|([A-Za-z_]\w*)|(&&|\|\||==|!=|<=|>=|[<>!()]))")


def _tokens(expr: str) -> list[str]:
    out, pos, expr = [], 0, expr.strip()
    while pos < len(expr):
        m = _TOKEN.match(expr, pos)
        if m is None or m.end() == pos:
            raise ValueError(f"cannot read the #if condition {expr!r} at {expr[pos:]!r}")
        out.append(m.group(0).strip())
        pos = m.end()
    return out


def names(expr: str) -> set[str]:
    return {t for t in _tokens(expr) if t[0].isalpha() or t[0] == "_"} - {"defined"}


def evaluate(expr: str, defs: Mapping[str, int | str]) -> bool:
    """A preprocessor condition (``defined``, ``!``, ``&&``, ``||``, comparisons, integers) on ``defs``.

    As the GLSL preprocessor: a name outside ``defined`` must be defined, as an integer.
    """
    toks = _tokens(expr)
    pos = 0

    def peek() -> str | None:
        return toks[pos] if pos < len(toks) else None

    def take(want: str | None = None) -> str:
        nonlocal pos
        t = peek()
        if t is None or (want is not None and t != want):
            raise ValueError(f"#if {expr}: expected {want or 'more'} at token {pos}")
        pos += 1
        return t

    def primary() -> int:
        t = take()
        if t == "(":
            v = either()
            take(")")
            return v
        if t == "!":
            return int(not primary())
        if t == "defined":
            paren = peek() == "("
            if paren:
                take("(")
            name = take()
            if paren:
                take(")")
            return int(name in defs)
        if t.isdigit():
            return int(t)
        if t not in defs:
            raise ValueError(f"#if {expr}: {t} is not defined (test it with defined({t}))")
        return int(defs[t])

    def compare() -> int:
        v = primary()
        ops = {"==": int.__eq__, "!=": int.__ne__, "<": int.__lt__, ">": int.__gt__, "<=": int.__le__,
               ">=": int.__ge__}
        while peek() in ops:
            op = ops[take()]
            v = int(op(v, primary()))
        return v

    def both() -> int:
        v = compare()
        while peek() == "&&":
            take()
            v = int(compare() and v)
        return v

    def either() -> int:
        v = both()
        while peek() == "||":
            take()
            v = int(both() or v)
        return v

    v = either()
    if peek() is not None:
        raise ValueError(f"#if {expr}: unexpected {peek()!r}")
    return bool(v)


@dataclasses.dataclass
class _Conditional:
    """One ``#if`` ... ``#endif``: its branches as (directive line, condition, body)."""

    branches: list[tuple[str, str, list[str | _Conditional]]]
    end: str = ""


def _condition(directive: str, rest: str) -> str:
    rest = rest.split("//")[0].strip()
    return {"ifdef": f"defined({rest})", "ifndef": f"!defined({rest})", "else": "1"}.get(directive, rest)


def resolve(text: str, defs: Mapping[str, int | str], known: Collection[str]) -> str:
    """Evaluate the conditionals of ``text`` that test only ``known`` names (the key's :data:`DEFINE_NAMES`).

    Those keep their taken branch and lose the rest, so the source holds only this variant's
    code; a conditional that tests any other name (VTK's markers) stays for the GLSL compiler,
    with its branches resolved inside. The result means what ``text`` means under ``defs``.
    """
    known_set = set(known)
    root: list[str | _Conditional] = []
    bodies = [root]
    open_: list[_Conditional] = []
    for line in text.split("\n"):
        m = _DIRECTIVE.match(line)
        if m is None:
            bodies[-1].append(line)
            continue
        directive, cond = m.group(1), _condition(m.group(1), m.group(2))
        if directive in ("if", "ifdef", "ifndef"):
            block = _Conditional([(line, cond, [])])
            bodies[-1].append(block)
            open_.append(block)
        elif not open_:
            raise ValueError(f"#{directive} without #if: {line!r}")
        elif directive == "endif":
            open_.pop().end = line
            bodies.pop()
            continue
        else:
            open_[-1].branches.append((line, cond, []))
            bodies.pop()
        bodies.append(open_[-1].branches[-1][2])
    if open_:
        raise ValueError(f"unterminated {open_[-1].branches[0][0]!r}")
    out: list[str] = []

    def emit(nodes: list[str | _Conditional]) -> None:
        for node in nodes:
            if isinstance(node, str):
                out.append(node)
            elif all(names(c) <= known_set for _, c, _ in node.branches):
                for _, c, body in node.branches:
                    if evaluate(c, defs):
                        emit(body)
                        break
            else:
                for line, _, body in node.branches:
                    out.append(line)
                    emit(body)
                out.append(node.end)

    emit(root)
    return "\n".join(out)


def define_lines(defs: Mapping[str, int | str]) -> str:
    return "// the variant (lightmodel.shaders.defines)\n" + "\n".join(f"#define {n} {v}" for n, v in defs.items())


def expand(name: str, subs: Mapping[str, object]) -> str:
    """Template ``name`` with its ``${...}`` names filled and its ``#include <chunk>`` lines expanded."""
    text = template(name).substitute(subs)
    return _INCLUDE.sub(lambda m: expand(m.group(1), subs).rstrip("\n"), text)
