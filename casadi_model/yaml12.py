"""A YAML 1.2 (core schema) loader on top of PyYAML.

PyYAML implements YAML 1.1, where ``1e5`` is a *string*, ``010`` is octal, ``yes`` is a
boolean and a repeated key silently wins. Study files are written by people who expect
YAML 1.2, so this loader resolves plain scalars by the YAML 1.2 core schema and refuses
duplicate keys.

Examples
--------
>>> load_yaml_text("a: 1e5\\nb: 206842.0e6\\nc: yes\\nd: 010\\ne: .inf")
{'a': 100000.0, 'b': 206842000000.0, 'c': 'yes', 'd': 10, 'e': inf}
"""

from __future__ import annotations

import re

import yaml

_BOOL = "tag:yaml.org,2002:bool"
_INT = "tag:yaml.org,2002:int"
_FLOAT = "tag:yaml.org,2002:float"
_NULL = "tag:yaml.org,2002:null"

_INT_RE = re.compile(r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$")
_FLOAT_RE = re.compile(
    r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
    r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$"
)
_BOOL_RE = re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$")
_NULL_RE = re.compile(r"^(?:~|null|Null|NULL|)$")


class DuplicateKeyError(yaml.YAMLError):
    """A mapping repeats a key."""


class Yaml12Loader(yaml.SafeLoader):
    """SafeLoader with YAML 1.2 core-schema scalars and no duplicate keys."""


Yaml12Loader.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers if tag not in (_BOOL, _INT, _FLOAT, _NULL)]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
Yaml12Loader.add_implicit_resolver(_BOOL, _BOOL_RE, list("tTfF"))
Yaml12Loader.add_implicit_resolver(_INT, _INT_RE, list("-+0123456789"))
Yaml12Loader.add_implicit_resolver(_FLOAT, _FLOAT_RE, list("-+.0123456789"))
Yaml12Loader.add_implicit_resolver(_NULL, _NULL_RE, ["~", "n", "N", ""])


def _construct_int(loader, node):
    text = loader.construct_scalar(node)
    if text.startswith("0o"):
        return int(text[2:], 8)
    if text.startswith("0x"):
        return int(text[2:], 16)
    return int(text, 10)


def _construct_float(loader, node):
    text = loader.construct_scalar(node).lower()
    if text.endswith(".inf"):
        return float("-inf") if text.startswith("-") else float("inf")
    if text == ".nan":
        return float("nan")
    return float(text)


def _construct_mapping(loader, node, deep=False):
    loader.flatten_mapping(node)
    seen = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        try:
            duplicate = key in seen
        except TypeError:  # unhashable key; let PyYAML complain
            duplicate = False
        if duplicate:
            raise DuplicateKeyError(
                f"duplicate key {key!r} (line {key_node.start_mark.line + 1})"
            )
        seen.add(key)
    return yaml.SafeLoader.construct_mapping(loader, node, deep=deep)


Yaml12Loader.add_constructor(_INT, _construct_int)
Yaml12Loader.add_constructor(_FLOAT, _construct_float)
Yaml12Loader.add_constructor("tag:yaml.org,2002:map", _construct_mapping)


def load_yaml_text(text: str):
    """Parse YAML text with YAML 1.2 core-schema scalars.

    Parameters
    ----------
    text : str
        The document.

    Returns
    -------
    object
        The parsed document (mappings, lists, str, int, float, bool, None).
    """
    return yaml.load(text, Loader=Yaml12Loader)  # noqa: S506 - SafeLoader subclass
