"""One car definition: the ties of ``SbwVehicle.ties`` (the same file the whole-car FMU is
built from) say which component parameters follow which others, e.g. the 4WS controller's
mass follows the vehicle's and the driver's wheelbase is the vehicle's ``lf + lr``.

Format (defined with the whole-car FMU's build, see the file's header): one tie a line,
``follower = expression``; ``#`` starts a comment. The follower is a ``component.parameter``
(a parameter or an unconnected input); the expression is arithmetic (``+ - * /``, unary
``-``, parentheses, numbers, ``min(a, b, ...)``) over ``component.parameter`` names,
evaluated in IEEE double precision left to right as written (Python's own evaluation order
of the same expression, so the bits equal the Rust build's). A follower is never the source
of another tie, so the order of the lines does not matter.

One rule for a follower given explicitly (a scenario override, ``--set``, ``--params``), the
same on both backends (the whole-car FMU applies the ties inside itself, the five-FMU master
through :func:`apply_ties`):

- a tied Real parameter given 0 follows its tie, as in ``SbwVehicle.fmu`` (whose tied Reals
  start at 0 because a tool may write every start value back); any other value overrides it;
- a tied Integer or Enumeration parameter (``lqg.architecture``) and a tied input
  (``fourws.mu``) always follow: the whole-car FMU does not even have them as variables.
  A value given for one is accepted when it is what the tie gives (so a parameter set that
  lists every value of a run, like the SSP's own ``SbwVehicle.ssv``, works on both backends)
  or 0 for a Real input, and refused in one line naming it otherwise.

:func:`apply_ties` says how each tie came out, so the output can show it.
"""

from __future__ import annotations

import ast
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError
from .ssv import Parameters, Value

_OPERATORS = {ast.Add: float.__add__, ast.Sub: float.__sub__, ast.Mult: float.__mul__, ast.Div: float.__truediv__}


@dataclass(frozen=True)
class Tie:
    """``target`` follows ``expression``, which reads the parameters ``sources``."""

    target: str
    expression: str
    sources: tuple[str, ...]
    tree: ast.expr


@dataclass(frozen=True)
class TiedValue:
    """The outcome of one tie for a run: its value, or the explicit value that won;
    ``given`` is the value given for the follower (None when none was)."""

    tie: Tie
    value: float
    overridden: bool
    given: Value | None = None

    def describe(self) -> str:
        if self.overridden:
            return f"{self.tie.target} = {self.value:g} (set explicitly; its tie {self.tie.expression} is not applied)"
        if self.given is not None and float(self.given) == 0.0 and self.value != 0.0:
            return f"{self.tie.target} = {self.value:g} (set to 0, which means follow: {self.tie.expression})"
        return f"{self.tie.target} = {self.value:g} (follows {self.tie.expression})"


def _names(tree: ast.AST, where: str) -> list[str]:
    """The ``component.parameter`` names of an expression; rejects anything but arithmetic."""
    names: list[str] = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute):
            if not isinstance(node.value, ast.Name):
                raise InputError(f"{where}: {ast.unparse(node)} is not a component.parameter name")
            names.append(f"{node.value.id}.{node.attr}")
        elif isinstance(node, ast.Name):
            continue
        elif isinstance(node, ast.Constant):
            if not isinstance(node.value, (int, float)) or isinstance(node.value, bool):
                raise InputError(f"{where}: {node.value!r} is not a number")
        elif isinstance(node, ast.Call):
            if not (isinstance(node.func, ast.Name) and node.func.id == "min" and node.args and not node.keywords):
                raise InputError(f"{where}: the only function is min(a, b, ...), got {ast.unparse(node)}")
        elif not isinstance(node, (ast.Expression, ast.BinOp, ast.UnaryOp, ast.Load, ast.USub, *_OPERATORS)):
            raise InputError(f"{where}: only + - * /, unary -, min() of numbers and component.parameter names are allowed")
    allowed = {id(n.value) for n in ast.walk(tree) if isinstance(n, ast.Attribute)}
    allowed |= {id(n.func) for n in ast.walk(tree) if isinstance(n, ast.Call)}
    for node in ast.walk(tree):
        if isinstance(node, ast.Name) and id(node) not in allowed:
            raise InputError(f"{where}: {node.id!r} is not a component.parameter name")
    return list(dict.fromkeys(names))


def parse_ties(text: str, where: str) -> list[Tie]:
    """The ties of a ``.ties`` document; ``where`` names it in errors."""
    ties: list[Tie] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        at = f"{where}:{number}"
        target, equals, expression = (part.strip() for part in line.partition("="))
        component, dot, parameter = target.partition(".")
        if not equals or not dot or not component.isidentifier() or not parameter.isidentifier():
            raise InputError(f"{at}: expected 'component.parameter = expression', got {raw.strip()!r}")
        try:
            tree = ast.parse(expression, mode="eval").body
        except SyntaxError:
            raise InputError(f"{at}: {expression!r} is not an arithmetic expression") from None
        ties.append(Tie(target, expression, tuple(_names(tree, at)), tree))
    return ties


def followers_of(ties: list[Tie], changed: set[str]) -> list[Tie]:
    """The ties that read any of the ``changed`` names."""
    return [t for t in ties if changed & set(t.sources)]


def evaluate(tie: Tie, values: Mapping[str, float]) -> float:
    """The value of ``tie`` for the parameter values ``values``."""
    return _evaluate(tie.tree, values, tie)


def read_ties(path: Path) -> list[Tie]:
    try:
        text = path.read_text()
    except OSError as error:
        raise InputError(f"{path}: cannot read the car's ties ({error.strerror})") from None
    return parse_ties(text, str(path))


def _evaluate(node: ast.expr, values: Mapping[str, float], tie: Tie) -> float:
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
        return float(node.value)
    if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name):
        name = f"{node.value.id}.{node.attr}"
        if name not in values:
            raise InputError(f"tie {tie.target} = {tie.expression}: the system has no parameter {name}")
        return float(values[name])
    if isinstance(node, ast.UnaryOp):
        return -_evaluate(node.operand, values, tie)
    if isinstance(node, ast.Call):
        return min(_evaluate(a, values, tie) for a in node.args)
    if isinstance(node, ast.BinOp):
        left, right = _evaluate(node.left, values, tie), _evaluate(node.right, values, tie)
        try:
            return _OPERATORS[type(node.op)](left, right)
        except ZeroDivisionError:
            raise InputError(f"tie {tie.target} = {tie.expression}: division by zero") from None
    raise InputError(f"tie {tie.target} = {tie.expression}: cannot evaluate {ast.unparse(node)}")


def _same(given: float, value: float) -> bool:
    return math.isclose(given, value, rel_tol=1e-12, abs_tol=0.0)


def apply_ties(
    ties: list[Tie],
    explicit: Parameters,
    defaults: Mapping[str, Value],
    integers: frozenset[str] = frozenset(),
    always: frozenset[str] = frozenset(),
) -> tuple[Parameters, list[TiedValue]]:
    """``explicit`` plus the value of every tie whose follower follows (see the module's
    rule). ``defaults`` (``component.parameter`` -> start value) fills what a tie reads and
    nobody set; a follower named in ``integers`` (an Integer or Enumeration parameter) gets
    the tie's value as an int; a follower named in ``always`` always follows (an InputError
    names one given another value). Returns the parameters and the outcome of each tie."""
    values: dict[str, float] = {k: float(v) for k, v in defaults.items() if not isinstance(v, str)}
    for component, group in explicit.items():
        for name, value in group.items():
            if not isinstance(value, str):
                values[f"{component}.{name}"] = float(value)
    out: Parameters = {c: dict(group) for c, group in explicit.items()}
    outcomes: list[TiedValue] = []
    for tie in ties:
        component, parameter = tie.target.split(".", 1)
        given = explicit.get(component, {}).get(parameter)
        if isinstance(given, str):
            raise InputError(f"{tie.target} is a number (it follows {tie.expression}), got {given!r}")
        value = evaluate(tie, values)
        if not math.isfinite(value):
            raise InputError(f"tie {tie.target} = {tie.expression} gives {value}")
        integer = tie.target in integers
        typed: Value = int(round(value)) if integer else value
        follows = given is None or (float(given) == 0.0 and not integer) or _same(float(given), float(typed))
        if not follows and tie.target in always:
            raise InputError(
                f"{tie.target} = {given:g} is refused: it always follows {tie.expression} (= {float(typed):g} here), "
                f"in the whole car as in the five FMUs; leave it out or set what it follows"
            )
        if not follows:
            outcomes.append(TiedValue(tie, float(given), True, given))  # type: ignore[arg-type]
            continue
        values[tie.target] = float(typed)
        out.setdefault(component, {})[parameter] = typed
        outcomes.append(TiedValue(tie, float(typed), False, given))
    return out, outcomes
