"""Study and pump files: YAML 1.2 numbers, validation messages, variants."""

import math
from pathlib import Path

import numpy as np
import pytest

from casadi_model.errors import StudyError
from casadi_model.loader import load_pump, load_study, pump_from_mapping
from casadi_model.pump import pump_to_mapping
from casadi_model.variants import apply_variant
from casadi_model.yaml12 import load_yaml_text
from tests.conftest import STUDIES, study_path


def test_yaml12_numbers_and_booleans():
    doc = load_yaml_text(
        "a: 1e5\nb: 206842.0e6\nc: -2.5E-3\nd: 0o17\ne: 0x1F\nf: yes\ng: on\n"
        "h: true\ni: .nan\nj: -.inf\nk: 010\nl: null\nm: 1_000"
    )
    assert doc["a"] == 1e5 and isinstance(doc["a"], float)
    assert doc["b"] == 206842.0e6 and doc["c"] == -2.5e-3
    assert doc["d"] == 15 and doc["e"] == 31 and doc["k"] == 10
    assert doc["f"] == "yes" and doc["g"] == "on" and doc["h"] is True
    assert math.isnan(doc["i"]) and doc["j"] == -math.inf and doc["l"] is None
    assert doc["m"] == "1_000"


@pytest.mark.parametrize(
    "text",
    [
        "1:30",
        "6:01",
        "12:30:00",
        "10_000",
        "1_0.5",
        "0b11",
        "2020-01-01",
        "on",
        "off",
        "y",
        "n",
        "=",
    ],
)
def test_yaml11_forms_stay_strings(text):
    assert load_yaml_text(f"a: {text}") == {"a": text}


def test_duplicate_keys_are_refused_at_any_depth():
    from casadi_model.yaml12 import DuplicateKeyError

    with pytest.raises(DuplicateKeyError, match=r"duplicate key 'kzz' \(line 2\)"):
        load_yaml_text("springs:\n  - {kzz: 1, kzz: 2}\n")


def test_duplicate_keys_are_refused(tmp_path):
    f = tmp_path / "dup.yaml"
    f.write_text("kind: modal\nkind: modal\n")
    with pytest.raises(StudyError, match="duplicate key 'kind'"):
        load_study(f)


def _baseline_mapping():
    from casadi_model.loader import read_yaml

    return read_yaml(study_path("pumps/baseline"))


@pytest.mark.parametrize(
    "edit, key, words",
    [
        (
            lambda d: d["mass"].__setitem__("m", -1.0),
            "mass.m",
            "expected a mass > 0 in kg, got -1.0",
        ),
        (
            lambda d: d["mass"].__setitem__("m", "6.159 N"),
            "mass.m",
            "expected a mass (kg), got '6.159 N' (a force)",
        ),
        (lambda d: d["mass"].__setitem__("m", "six kg"), "mass.m", "got 'six kg'"),
        (lambda d: d["mass"]["inertia"].__setitem__("Ixx", 0.10618), "mass.inertia", "triangle"),
        (
            lambda d: d["mass"]["inertia"].__setitem__("Ixz", 0.05),
            "mass.inertia",
            "positive definite",
        ),
        (
            lambda d: d["springs"][0]["rigidity"].__setitem__("kzz", -5.0),
            "springs[0].rigidity.kzz",
            "stiffness >= 0",
        ),
        (
            lambda d: d["springs"][1].__setitem__("postion", [0, 0, 0]),
            "springs[1].postion",
            "unknown key",
        ),
        (
            lambda d: d["springs"][1]["rigidity"].pop("kyy"),
            "springs[1].rigidity.kyy",
            "missing key",
        ),
        (
            lambda d: d["springs"][2].__setitem__("position", [0.0, 0.0]),
            "springs[2].position",
            "list of 3",
        ),
        (
            lambda d: d["springs"][2].__setitem__("position", [30.0, 32.0, -52.0]),
            "springs[2].position[0]",
            "a plain number is metres",
        ),
        (lambda d: d["springs"][3].__setitem__("name", "spring1"), "springs[3].name", "unique"),
        (
            lambda d: d["excitation"].__setitem__("speed", float("nan")),
            "excitation.speed",
            "finite",
        ),
        (
            lambda d: d["excitation"].__setitem__("harmonics", [3]),
            "excitation.harmonics[0]",
            "one of 1, 2",
        ),
        (lambda d: d.__setitem__("springs", d["springs"][:1]), "springs", "all six DOF"),
        (lambda d: d["springs"][0].__setitem__("helical", {}), "springs[0]", "exactly one of"),
    ],
)
def test_pump_validation_messages(edit, key, words):
    data = _baseline_mapping()
    edit(data)
    with pytest.raises(StudyError) as info:
        pump_from_mapping(data, "pump.yaml")
    text = str(info.value)
    assert text.startswith(f"pump.yaml: {key}: "), text
    assert words in text, text


def test_unknown_keys_are_reported_before_missing_ones():
    data = _baseline_mapping()
    data["mass"]["inertia"]["IXX"] = data["mass"]["inertia"].pop("Ixx")
    with pytest.raises(StudyError, match=r"mass\.inertia\.IXX: unknown key"):
        pump_from_mapping(data, "pump.yaml")


def test_helical_geometry_gives_the_same_pump_within_rounding():
    data = _baseline_mapping()
    for s in data["springs"]:
        s.pop("rigidity")
        s["helical"] = {
            "wire_diameter": 1.2e-3,
            "mean_radius": 7.0e-3,
            "active_coils": 1,
            "E": 2.06842e11,
            "G": 7.929e10,
            "ktx": 1.1551,
            "kty": 1.1551,
            "ktz": 0.0,
        }
    pump = pump_from_mapping(data, "pump.yaml")
    assert pump.springs[0].rigidity.kxx == pytest.approx(19538, abs=0.5)
    assert pump.springs[0].rigidity.kzz == pytest.approx(7490, abs=0.5)


def test_mass_matrix_form_is_accepted_and_checked():
    data = _baseline_mapping()
    m = data["mass"]
    M = np.zeros((6, 6))
    M[:3, :3] = m["m"] * np.eye(3)
    M[3:, 3:] = [[0.010618, 0, -0.005343], [0, 0.025819, 0], [-0.005343, 0, 0.02388]]
    data["mass"] = {"matrix": M.tolist()}
    pump = pump_from_mapping(data, "pump.yaml")
    assert pump.mass.Ixz == pytest.approx(0.005343) and pump.mass.m == 6.159
    M[0, 4] = 0.1
    data["mass"] = {"matrix": M.tolist()}
    with pytest.raises(StudyError, match="Eq. 7 mass matrix"):
        pump_from_mapping(data, "pump.yaml")


def test_round_trip_of_a_pump_through_its_mapping(baseline_pump):
    again = pump_from_mapping(pump_to_mapping(baseline_pump), "x.yaml")
    assert again == baseline_pump


def test_study_with_inline_pump_and_relative_path(tmp_path):
    study = load_study(study_path("baseline_modal"))
    assert study.kind == "modal" and study.name == "baseline_modal"
    assert Path(study.pump_source) == (STUDIES / "pumps" / "baseline.yaml").resolve()
    import json

    inline = tmp_path / "inline.yaml"
    inline.write_text(json.dumps({"kind": "modal", "title": "t", "pump": _baseline_mapping()}))
    assert load_study(inline).pump == study.pump


def test_study_errors_name_file_and_key(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text("kind: modal\ntitle: t\npump: nowhere.yaml\n")
    with pytest.raises(StudyError, match=r"s\.yaml: pump: pump file not found"):
        load_study(f)
    f.write_text("kind: modle\ntitle: t\npump: x\n")
    with pytest.raises(StudyError, match=r"s\.yaml: kind: expected one of .*modal"):
        load_study(f)
    f.write_text("- just\n- a list\n")
    with pytest.raises(StudyError, match=r"\(document\): expected a mapping"):
        load_study(f)
    f.write_text("kind: modal\ntitle: [unclosed\n")
    with pytest.raises(StudyError, match="YAML syntax error at line"):
        load_study(f)


def test_variants_change_only_their_target(baseline_pump):
    v = apply_variant(
        baseline_pump,
        {"name": "c1", "target": "suspension", "rigidity": {"kzz": 3700.0}},
        "s.yaml",
        "variants[0]",
    )
    assert [s.rigidity.kzz for s in v.springs] == [3700.0] * 4 + [7490.0]
    assert apply_variant(baseline_pump, {"name": "as is"}, "s.yaml", "variants[1]") is baseline_pump
    with pytest.raises(StudyError, match=r"variants\[2\]\.target: expected one of"):
        apply_variant(
            baseline_pump,
            {"name": "x", "target": "nope", "rigidity": {"kzz": 1.0}},
            "s.yaml",
            "variants[2]",
        )
    with pytest.raises(StudyError, match=r"variants\[3\]: .*all six DOF"):
        apply_variant(
            baseline_pump,
            {
                "name": "x",
                "target": "suspension",
                "rigidity": {"kxx": 0.0, "kyy": 0.0, "ktx": 0.0, "kty": 0.0},
            },
            "s.yaml",
            "variants[3]",
        )


def test_first_error_is_the_first_in_document_order():
    data = _baseline_mapping()
    data["gravity"] = -1.0
    data["springs"][0]["rigidity"]["kzz"] = "soft"
    data["mass"]["m"] = 0.0
    with pytest.raises(StudyError, match=r"^pump\.yaml: mass\.m: expected a mass > 0 in kg"):
        pump_from_mapping(data, "pump.yaml")


def test_missing_keys_in_their_required_order():
    data = _baseline_mapping()
    for k in ("rod_length", "speed"):
        data["excitation"].pop(k)
    with pytest.raises(StudyError, match=r"excitation\.speed: missing key; expected a crank"):
        pump_from_mapping(data, "pump.yaml")


@pytest.mark.parametrize("value", [1.0, True, "3"])
def test_integers_are_ints(value):
    data = _baseline_mapping()
    data["excitation"]["harmonics"] = [value]
    with pytest.raises(StudyError, match=r"excitation\.harmonics\[0\]: expected "):
        pump_from_mapping(data, "pump.yaml")


def test_tie_of_text_is_a_one_line_error(tmp_path):
    from casadi_model.cli import main

    f = tmp_path / "tie.yaml"
    f.write_text(
        study_path("opt_sag")
        .read_text()
        .replace("kxx: 2.6087", "kxx: abc")
        .replace("pumps/baseline.yaml", str(study_path("pumps/baseline")))
    )
    with pytest.raises(
        StudyError,
        match=r"variables\[0\]\.tie\.kxx: expected a factor > 0, "
        r"got 'abc'",
    ):
        load_study(f)
    assert main(["check", str(f)]) == 2


def test_with_changes_is_apply_variant(baseline_pump):
    for variant in (
        {"name": "c1", "target": "suspension", "rigidity": {"kzz": 3700.0}},
        {"name": "p", "target": "shockloop", "position": [0.004, 0.0, 0.0423]},
        {
            "name": "b",
            "target": "spring2",
            "rigidity": {"kxx": 12000, "ktz": 0.5},
            "position": [0.03, -0.03, -0.05],
        },
    ):
        via_study = apply_variant(baseline_pump, variant, "s.yaml", "variants[0]")
        direct = baseline_pump.with_changes(
            target=variant["target"],
            rigidity=variant.get("rigidity"),
            position=variant.get("position"),
        )
        assert direct == via_study
        assert direct != baseline_pump


def test_with_changes_examples_of_the_issue(baseline_pump):
    soft = baseline_pump.with_changes(target="suspension", rigidity={"kzz": 12000})
    assert [s.rigidity.kzz for s in soft.springs] == [12000.0] * 4 + [7490.0]
    moved = baseline_pump.with_changes(target="shockloop", position=[0.004, 0.0, 0.0423])
    assert moved.springs[4].position == (0.004, 0.0, 0.0423)
    assert moved.springs[:4] == baseline_pump.springs[:4]
    in_units = baseline_pump.with_changes(target="suspension", rigidity={"kzz": "12 N/mm"})
    assert in_units == soft


@pytest.mark.parametrize(
    "changes, match",
    [
        (
            {"target": "nope", "rigidity": {"kzz": 1.0}},
            r"^with_changes: target: expected one of spring1, .*suspension, got 'nope'$",
        ),
        ({"target": "suspension", "rigidity": {"kqq": 1.0}}, r"rigidity\.kqq: unknown key"),
        (
            {"target": "suspension", "rigidity": {"kzz": -1.0}},
            r"rigidity\.kzz: expected a stiffness",
        ),
        ({"target": "suspension", "rigidity": {"kzz": float("nan")}}, r"rigidity\.kzz: expected"),
        ({"target": "suspension", "rigidity": {"kzz": "12 N"}}, r"expected a stiffness \(N/m\)"),
        ({"target": "shockloop", "position": [0.004, 0.0]}, r"position: expected a list of 3"),
        ({"target": "shockloop", "position": [4.0, 0.0, 0.0423]}, r"position\[0\]: expected a len"),
    ],
)
def test_with_changes_refuses(baseline_pump, changes, match):
    with pytest.raises(StudyError, match=match):
        baseline_pump.with_changes(**changes)


def test_with_changes_is_data_and_apply_variant_checks_the_pump_is_held(baseline_pump):
    """``with_changes`` needs no model (pump.py is a leaf); a variant that frees the pump is
    refused by :func:`apply_variant`, which runs the six-DOF check."""
    free = {"kxx": 0.0, "kyy": 0.0, "ktx": 0.0, "kty": 0.0}
    loose = baseline_pump.with_changes(target="suspension", rigidity=free)
    assert [s.rigidity.kxx for s in loose.springs[:4]] == [0.0] * 4
    variant = {"name": "loose", "target": "suspension", "rigidity": free}
    with pytest.raises(
        StudyError,
        match=r"^s\.yaml: variants\[0\]: expected springs that hold the pump in all six DOF",
    ):
        apply_variant(baseline_pump, variant, "s.yaml", "variants[0]")


def test_every_shipped_study_and_pump_file_validates():
    """Every study loads as its kind with only that kind's keys, on a pump that is held in all
    six DOF (K positive definite, from the model's Function)."""
    from casadi_model.assembly import stiffness_matrix_numeric
    from casadi_model.kinds import kind_schema, known_kinds

    studies = sorted(STUDIES.glob("*.yaml"))
    assert len(studies) >= 20
    for path in studies:
        study = load_study(path)
        assert study.kind in known_kinds() and study.name == path.stem, path.name
        assert set(study.settings) <= set(kind_schema(study.kind)[0]), path.name
        assert study.pump.springs, path.name
    pumps = sorted((STUDIES / "pumps").glob("*.yaml"))
    assert pumps
    for path in pumps:
        pump = load_pump(path)
        assert pump.mass.m > 0 and len({s.name for s in pump.springs}) == len(pump.springs)
        assert np.linalg.eigvalsh(stiffness_matrix_numeric(pump)).min() > 0, path.name
