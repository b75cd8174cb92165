"""Typed option tables: a frozen dataclass per scenario table ([controller], [detector], [reaction]), each field
carrying its accepted TOML types, its unit, its choices and one line of meaning (`option`). The dataclass field
default is the one default of that option; the scenario schema, the docs table and the builders read it from
here. Standard library only (safe at runtime import)."""

from __future__ import annotations

import dataclasses

NUM = (int, float)
LIST_NUM = (list, int, float)     # a number, or one per joint


def option(default, types, unit: str = "", doc: str = "", choices: tuple | None = None):
    """A dataclass field with its schema: `types` the TOML value types accepted (a type or a tuple), `unit` as
    printed in the docs, `choices` the allowed strings (None: any). A default None means unset: derived or off
    (the doc says which)."""
    types = types if isinstance(types, tuple) else (types,)
    return dataclasses.field(default=default, metadata={"types": types, "unit": unit, "doc": doc,
                                                        "choices": choices})


def schema(cls) -> dict:
    """{field: accepted types} of an option table (the scenario loader's SCHEMA entry)."""
    return {f.name: f.metadata["types"] for f in dataclasses.fields(cls)}


def choices(cls, table: str) -> dict:
    """{'table.field': allowed strings} for the fields of `cls` with choices."""
    return {f"{table}.{f.name}": f.metadata["choices"] for f in dataclasses.fields(cls) if f.metadata["choices"]}


def frozen_value(v):
    """A TOML value as an option field holds it: lists become tuples (the options are immutable)."""
    return tuple(frozen_value(x) for x in v) if isinstance(v, list) else v


def build(cls, table: dict):
    """`cls(**table)` with lists frozen to tuples; the table's keys and types were checked by the caller."""
    return cls(**{k: frozen_value(v) for k, v in table.items()})


def as_table(opts) -> dict:
    """The options as a TOML-like dict of the fields that differ from their defaults (tuples as lists)."""
    out = {}
    for f in dataclasses.fields(opts):
        v = getattr(opts, f.name)
        if v != f.default:
            out[f.name] = list(v) if isinstance(v, tuple) else v
    return out


def _fmt(v) -> str:
    """A default as the docs print it: unset (None: derived or off, the meaning says which), true/false, text."""
    if v is None:
        return "unset"
    if isinstance(v, bool):
        return "true" if v else "false"
    return f"{v:g}" if isinstance(v, float) else str(v)


def markdown(cls, table: str) -> str:
    """The docs table of an option table: field, default, unit, meaning (docs/scenarios.md is made of these)."""
    rows = [f"| `[{table}]` field | default | unit | meaning |", "|---|---|---|---|"]
    for f in dataclasses.fields(cls):
        m = f.metadata
        ch = f" ({', '.join(m['choices'])})" if m["choices"] else ""
        doc = f"{m['doc']}{ch}".replace("|", "\\|")
        rows.append(f"| `{f.name}` | `{_fmt(f.default)}` | {m['unit'] or '-'} | {doc} |")
    return "\n".join(rows)
