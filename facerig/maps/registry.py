"""One canonical definition per concept: a :class:`Registry` of named records.

A family (the blend methods, the colour modes) is one record per member: its name, the
other names it is known by, and each *form* the stages read (the numpy function, the fused
kernel's code, the shader text, ...) as a field marked by :func:`form`. Adding a member is
one record; adding a form is one field, and :func:`forms` lists them for the test that
holds every form to the numpy reference. The registry maps canonical names to records in
order, resolves any spelling (any case, spaces around it, an alias) to the canonical name,
and its error lists every valid one. After colour-science's ``CanonicalMapping``.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from dataclasses import field, fields
from typing import Any, Protocol, TypeVar

from facerig.errors import InputError

__all__ = ["Definition", "Registry", "form", "forms"]


class Definition(Protocol):
    """What a registry's records have: a canonical name and the other names it goes by."""

    name: str
    aliases: tuple[str, ...]


D = TypeVar("D", bound=Definition)


def form(**options: Any) -> Any:
    """A record field that is one of the concept's forms (a :func:`dataclasses.field`)."""
    return field(metadata={"form": True}, **options)


def forms(record: type) -> tuple[str, ...]:
    """The form fields of a record type (a dataclass), in the order it declares them."""
    return tuple(f.name for f in fields(record) if f.metadata.get("form"))


class Registry(Mapping[str, D]):
    """The records of one family by canonical name, in the order given; ``aliases`` maps
    each other name to its canonical one. Names are lower case and each is used once."""

    def __init__(self, what: str, plural: str, records: Iterable[D]):
        self.what, self.plural = what, plural
        self._records: dict[str, D] = {}
        self.aliases: dict[str, str] = {}
        for record in records:
            names = (record.name, *record.aliases)
            for name in names:
                if (name in self._records or name in self.aliases or names.count(name) > 1
                        or name != name.strip().lower()):
                    raise ValueError(f"{what} {name!r} is named twice or not in lower case")
            self._records[record.name] = record
            self.aliases.update(dict.fromkeys(record.aliases, record.name))

    def __getitem__(self, name: str) -> D:
        return self._records[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._records)

    def __len__(self) -> int:
        return len(self._records)

    def resolve(self, name: str) -> str:
        """The canonical name of ``name`` or an alias; the error lists every valid name."""
        key = str(name).strip().lower()
        key = self.aliases.get(key, key)
        if key not in self._records:
            valid = ", ".join([*self._records, *self.aliases])
            raise InputError(f"unknown {self.what} {name!r}; valid {self.plural}: {valid}")
        return key

    def lookup(self, name: str) -> D:
        """The record of ``name`` or an alias (any case), as :meth:`resolve` finds it."""
        return self._records[self.resolve(name)]

    def having(self, form_name: str) -> tuple[str, ...]:
        """The canonical names whose record holds the form ``form_name`` (not None)."""
        return tuple(name for name, record in self._records.items()
                     if getattr(record, form_name) is not None)
