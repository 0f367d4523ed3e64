"""Enumeration values by item name: ``--set sbw.architecture=Mechanical`` as well as
``--set sbw.architecture=1``. The items are read from the FMU's own TypeDefinitions
(fmpy's model description, ``declaredType.items``), never from a copied table; names are
matched in any letter case."""

from __future__ import annotations

import difflib
from collections.abc import Mapping

from fmpy.model_description import ModelDescription

from .errors import InputError

#: Variable name -> {item name: value}, for every Enumeration variable of a model.
Items = dict[str, dict[str, int]]

_TABLES: dict[str, Items] = {}


def enumeration_items(md: ModelDescription) -> Items:
    """The items of each Enumeration variable of ``md`` (computed once per GUID)."""
    if md.guid not in _TABLES:
        table: Items = {}
        for v in md.modelVariables:
            declared = v.declaredType
            if v.type == "Enumeration" and declared is not None:
                table[v.name] = {str(item.name): int(str(item.value)) for item in declared.items}
        _TABLES[md.guid] = table
    return _TABLES[md.guid]


def item_value(name: str, items: Mapping[str, int], text: str) -> int:
    """The value of the item ``text`` (any letter case) of the enumeration ``name``; an
    InputError lists the items when there is none such."""
    wanted = text.strip().casefold()
    for item, value in items.items():
        if item.casefold() == wanted:
            return value
    choices = ", ".join(f"{item} ({value})" for item, value in items.items())
    near = difflib.get_close_matches(wanted, [i.casefold() for i in items], n=1, cutoff=0.5)
    hint = next((f"; did you mean {i}?" for i in items if near and i.casefold() == near[0]), "")
    raise InputError(f"{name}: {text!r} is not one of its items{hint} (items: {choices})")


def by_name(name: str, value: object, items: Items, label: str = "") -> object:
    """``value``, or for text given to an Enumeration variable ``name`` the item's number
    (``label`` names the variable in errors, e.g. ``sbw.architecture``)."""
    if isinstance(value, str) and name in items:
        return item_value(label or name, items[name], value)
    return value


def resolve(parameters: Mapping[str, Mapping[str, object]], models: Mapping[str, ModelDescription]) -> dict[str, dict[str, object]]:
    """``parameters`` by component with every enumeration item name replaced by its number,
    read from the component's model description in ``models`` (components without one are
    left as they are)."""
    out: dict[str, dict[str, object]] = {}
    for component, group in parameters.items():
        items = enumeration_items(models[component]) if component in models else {}
        out[component] = {n: by_name(n, v, items, f"{component}.{n}") for n, v in group.items()}
    return out
