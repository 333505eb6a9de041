"""YAML 1.2 (core schema) by ``ruamel.yaml``'s safe loader, with the house's stricter rules.

ruamel.yaml reads YAML 1.2: ``1e5`` is a number, ``010`` is ten, ``yes`` and ``6:01`` are
strings. Where it is more lenient than the 1.2 core schema, this module narrows it: a digit
separator (``10_000``) or a binary literal (``0b11``) stays a string, a date stays a string
(the core schema has no timestamps), and a repeated key is refused.

Examples
--------
>>> load_yaml_text("a: 1e5\\nb: 206842.0e6\\nc: yes\\nd: 010\\ne: .inf\\nf: 10_000")
{'a': 100000.0, 'b': 206842000000.0, 'c': 'yes', 'd': 10, 'e': inf, 'f': '10_000'}
"""

from __future__ import annotations

from ruamel.yaml import YAML
from ruamel.yaml.constructor import SafeConstructor
from ruamel.yaml.error import YAMLError

__all__ = ["DuplicateKeyError", "YAMLError", "load_yaml_text"]


class DuplicateKeyError(YAMLError):
    """A mapping repeats a key."""


class _CoreConstructor(SafeConstructor):
    """ruamel's safe constructor narrowed to the YAML 1.2 core schema; no duplicate keys."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            try:
                duplicate = key in seen
            except TypeError:  # unhashable key; ruamel complains itself
                duplicate = False
            if duplicate:
                raise DuplicateKeyError(
                    f"duplicate key {key!r} (line {key_node.start_mark.line + 1})"
                )
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def _number_or_text(construct):
    def constructor(self, node):
        text = self.construct_scalar(node)
        if "_" in text or text.lstrip("+-").lower().startswith("0b"):
            return text  # 10_000, 0b11: not numbers in the core schema
        return construct(self, node)

    return constructor


_CoreConstructor.add_constructor(
    "tag:yaml.org,2002:int", _number_or_text(SafeConstructor.construct_yaml_int)
)
_CoreConstructor.add_constructor(
    "tag:yaml.org,2002:float", _number_or_text(SafeConstructor.construct_yaml_float)
)
for _tag in ("tag:yaml.org,2002:timestamp", "tag:yaml.org,2002:value"):
    _CoreConstructor.add_constructor(_tag, SafeConstructor.construct_yaml_str)


def _parser() -> YAML:
    yaml = YAML(typ="safe", pure=True)
    yaml.version = (1, 2)
    yaml.Constructor = _CoreConstructor
    return yaml


def load_yaml_text(text: str):
    """Parse YAML text by the YAML 1.2 core schema, refusing duplicate keys.

    Parameters
    ----------
    text : str
        The document.

    Returns
    -------
    object
        The parsed document (dicts, lists, str, int, float, bool, None).

    Raises
    ------
    DuplicateKeyError
        A mapping repeats a key.
    ruamel.yaml.error.YAMLError
        Any other syntax error (with ``problem`` and ``problem_mark``).

    Examples
    --------
    >>> load_yaml_text("kzz: 18.7 N/mm\\nspeed: 1:30")
    {'kzz': '18.7 N/mm', 'speed': '1:30'}
    """
    return _parser().load(text)
