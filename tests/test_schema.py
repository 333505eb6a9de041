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
    proc = subprocess.run([sys.executable, "-m", "casadi_model", "schema", *flags], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)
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
    return [f"{'/'.join(map(str, e.absolute_path)) or '(document)'}: {e.message}"
            for e in validator.iter_errors(data)]


def test_schema_written_to_a_file_is_the_same(tmp_path):
    out = tmp_path / "study.schema.json"
    proc = subprocess.run([sys.executable, "-m", "casadi_model", "schema", "--out", str(out)],
                          cwd=ROOT, capture_output=True, text=True, timeout=120)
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
    from casadi_model.loader import read_yaml
    from casadi_model.errors import StudyError

    marked = [p for p in sorted(CORPUS.glob("*.yaml")) if schema_mark(p) == "unparsable"]
    assert marked
    for path in marked:
        with pytest.raises(StudyError):
            read_yaml(path)
