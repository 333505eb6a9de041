"""The exported JSON Schema (``casadi-model schema``) agrees with the loader.

* Every ``studies/*.yaml`` is valid against the study schema and every ``studies/pumps/*.yaml``
  against the pump schema, checked by the ``jsonschema`` library (draft 2020-12), not by our
  own validator.
* Every bad-input corpus file marked ``# schema: invalid`` fails the schema; every file marked
  ``# schema: valid`` (a problem JSON Schema cannot express: singular K, a non-positive-definite
  inertia tensor, a missing pump file, infinity where no bound applies, a run-time check) passes
  it, so the schema is never stricter than ``casadi-model check``.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import jsonschema
import pytest

from casadi_model.yaml12 import load_yaml_text

ROOT = Path(__file__).resolve().parents[1]
CORPUS = Path(__file__).resolve().parent / "bad_inputs"
STUDIES = sorted((ROOT / "studies").glob("*.yaml"))
PUMPS = sorted((ROOT / "studies" / "pumps").glob("*.yaml"))


def exported_schema(*flags) -> dict:
    """The schema as ``casadi-model schema`` prints it."""
    proc = subprocess.run(
        [sys.executable, "-m", "casadi_model", "schema", *flags],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


@pytest.fixture(scope="module")
def study_validator():
    schema = exported_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


@pytest.fixture(scope="module")
def pump_validator():
    schema = exported_schema("--pump")
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def load(path: Path):
    return load_yaml_text(path.read_text(encoding="utf-8"))


def schema_mark(path: Path) -> str:
    for line in path.read_text(encoding="utf-8").splitlines()[:6]:
        if line.startswith("# schema:"):
            return line.split(":", 1)[1].strip()
    raise AssertionError(f"{path.name}: no '# schema:' header")


def errors_of(validator, data) -> list[str]:
    return [
        f"{'/'.join(map(str, e.absolute_path)) or '(document)'}: {e.message}"
        for e in validator.iter_errors(data)
    ]


def test_schema_written_to_a_file_is_the_same(tmp_path):
    out = tmp_path / "study.schema.json"
    proc = subprocess.run(
        [sys.executable, "-m", "casadi_model", "schema", "--out", str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert json.loads(out.read_text()) == exported_schema()


@pytest.mark.parametrize("path", STUDIES, ids=[p.stem for p in STUDIES])
def test_every_study_file_is_valid(path, study_validator):
    assert errors_of(study_validator, load(path)) == []


@pytest.mark.parametrize("path", PUMPS, ids=[p.stem for p in PUMPS])
def test_every_pump_file_is_valid(path, pump_validator):
    assert errors_of(pump_validator, load(path)) == []


def test_schema_knows_every_kind(study_validator):
    from casadi_model.studies import known_kinds

    assert study_validator.schema["properties"]["kind"]["enum"] == known_kinds()


CORPUS_FILES = [p for p in sorted(CORPUS.glob("*.yaml")) if schema_mark(p) != "unparsable"]


@pytest.mark.parametrize("path", CORPUS_FILES, ids=[p.stem for p in CORPUS_FILES])
def test_corpus_against_schema(path, study_validator):
    found = errors_of(study_validator, load(path))
    if schema_mark(path) == "invalid":
        assert found, f"{path.name}: a schema-level error that the JSON Schema accepts"
    else:
        assert not found, f"{path.name}: the schema rejects a file it should accept: {found}"


def test_unparsable_corpus_files_do_not_parse():
    from casadi_model.errors import StudyError
    from casadi_model.loader import read_yaml

    marked = [p for p in sorted(CORPUS.glob("*.yaml")) if schema_mark(p) == "unparsable"]
    assert marked
    for path in marked:
        with pytest.raises(StudyError):
            read_yaml(path)


def test_schema_accepts_quantities_with_units(pump_validator, study_validator):
    """Editors must not flag ``18.7 N/mm``: the exported schema takes the string form."""
    pump = load(ROOT / "studies" / "pumps" / "baseline.yaml")
    pump["springs"][0]["rigidity"]["kzz"] = "18.7 N/mm"
    pump["springs"][0]["position"] = ["30.2 mm", "32.0 mm", "-52.5 mm"]
    pump["excitation"]["speed"] = "3450 rpm"
    assert errors_of(pump_validator, pump) == []
    study = load(ROOT / "studies" / "opt_sag.yaml")
    study["variables"][0].update(lower="3.7 N/mm", upper="18.7 N/mm")
    assert errors_of(study_validator, study) == []
    for not_a_quantity in ("10_000", "6:01", "abc", "18.7"):
        pump["springs"][0]["rigidity"]["kzz"] = not_a_quantity
        assert errors_of(pump_validator, pump), not_a_quantity


def test_loader_validates_against_the_exported_schema():
    """The loader's schema of a kind is the exported one's branch for that kind."""
    from casadi_model.kinds import kind_schema, known_kinds, study_file_schema

    exported = study_file_schema()
    for kind, branch in zip(known_kinds(), exported["allOf"]):
        assert branch["if"]["properties"]["kind"]["const"] == kind
        props, required = kind_schema(kind)
        assert {k: v for k, v in branch["then"]["properties"].items() if k in props} == props
