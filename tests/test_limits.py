"""Work sized before it starts: YAML documents (size, nesting, alias expansion) refused fast,
in one line, before they are built; the corpus (``tests/bad_inputs/yaml_*``) holds the small
cases, the large ones are made here."""

from __future__ import annotations

import time

import pytest

from casadi_model.errors import StudyError
from casadi_model.loader import read_yaml
from casadi_model.yaml12 import MAX_CHARS, MAX_DEPTH, MAX_NODES, TooLargeError, load_yaml_text


def refused_fast(path, within_s: float = 1.0) -> str:
    start = time.monotonic()
    with pytest.raises(StudyError) as info:
        read_yaml(path)
    assert time.monotonic() - start < within_s
    message = str(info.value)
    assert "\n" not in message and len(message) < 300, message
    return message


def test_a_million_key_mapping_is_refused_by_its_size_unread(tmp_path):
    path = tmp_path / "huge.yaml"
    path.write_text("{" + ", ".join(f"k{i}: {i}" for i in range(1_000_000)) + "}\n")
    message = refused_fast(path)
    assert f"more than the {MAX_CHARS} a study or pump file may have" in message
    assert message.startswith(f"{path}: (file): is ")


def test_many_nodes_under_the_size_limit_are_counted(tmp_path):
    path = tmp_path / "wide.yaml"
    path.write_text("[" + ", ".join("1" for _ in range(MAX_NODES + 10)) + "]\n")
    assert f"more than {MAX_NODES} nodes" in refused_fast(path, within_s=5.0)


def test_the_budget_counts_expanded_aliases_in_linear_time():
    # 30 levels of doubling: 2**30 leaves from 1 kB; refused while composing, no expansion
    lines = ["a0: &a0 [x, x]"] + [f"a{i}: &a{i} [*a{i - 1}, *a{i - 1}]" for i in range(1, 30)]
    start = time.monotonic()
    with pytest.raises(TooLargeError, match="alias bomb"):
        load_yaml_text("\n".join(lines))
    assert time.monotonic() - start < 0.5


def test_nesting_at_the_limit_loads_and_beyond_it_does_not():
    assert load_yaml_text("a: " + "[" * (MAX_DEPTH - 1) + "]" * (MAX_DEPTH - 1)) is not None
    with pytest.raises(TooLargeError, match=f"nested deeper than {MAX_DEPTH}"):
        load_yaml_text("a: " + "[" * 2000 + "]" * 2000)


def test_shared_anchors_within_the_budget_still_load():
    data = load_yaml_text("base: &b {kzz: 18700}\none: *b\ntwo: *b\n")
    assert data["one"] == data["two"] == {"kzz": 18700}


def test_a_file_that_is_not_utf8_is_one_line(tmp_path):
    path = tmp_path / "binary.yaml"
    path.write_bytes(b"kind: modal\n\xff\xfe\n")
    assert "not UTF-8 text" in refused_fast(path)
