"""icetraj.Case: case files and dicts, keys set by their case-file paths, checked at once."""
import json

import numpy as np
import pytest

import icetraj

IN, FT = 0.0254, 0.3048


@pytest.fixture
def square(source_dir):
    return icetraj.load_case(source_dir / "cases/uniform_2d_square_mc.yaml")


def test_keys_read_back_in_si(square):
    assert square["monte_carlo.samples"] == 60000
    assert square["fragment.thickness"] == pytest.approx(1.44 * IN, rel=1e-15)
    assert square["release.position[1]"] == pytest.approx(0.4 * FT, rel=1e-15)
    assert square["targets[0].name"] == "engine_inlet"
    assert "fragment.length" in square and "fragment.nothing" not in square
    with pytest.raises(KeyError, match="fragment.nothing: not in the resolved case"):
        square["fragment.nothing"]


def test_set_takes_values_with_units_and_bare_numbers(square):
    square["monte_carlo.samples"] = 5000
    square["fragment.thickness"] = "0.3 in"
    assert square["monte_carlo.samples"] == 5000
    assert square["fragment.thickness"] == pytest.approx(0.3 * IN, rel=1e-15)
    square["fragment.thickness"] = 0.1  # units: us, so a bare length is in ft, as in the file
    assert square["fragment.thickness"] == pytest.approx(0.1 * FT, rel=1e-15)
    square["release.position"] = [np.float64(1.0), "2 ft", 0]  # numpy numbers, lists
    assert square["release.position"] == pytest.approx([1 * FT, 2 * FT, 0], rel=1e-15)
    assert square.overrides == [("monte_carlo.samples", "5000"), ("fragment.thickness", "0.1"),
                                ("release.position", '[1.0, "2 ft", 0]')]


def test_a_bad_value_is_refused_with_the_case_files_message_and_changes_nothing(square):
    with pytest.raises(icetraj.InputError) as e:
        square["fragment.thickness"] = "-1 in"
    assert isinstance(e.value, ValueError)
    assert str(e.value).startswith('fragment.thickness: must be > 0, got "-1 in" (override fragment.thickness = "-1 in" on ')
    assert square["fragment.thickness"] == pytest.approx(1.44 * IN, rel=1e-15)
    assert square.overrides == []
    with pytest.raises(icetraj.InputError, match='fragment.thicknes: unknown key; did you mean "thickness"'):
        square["fragment.thicknes"] = "0.3 in"
    with pytest.raises(icetraj.InputError, match="monte_carlo.samples: must be >= 1"):
        square["monte_carlo.samples"] = 0
    with pytest.raises(icetraj.InputError, match="key path"):
        square["fragment..thickness"] = 1
    with pytest.raises(icetraj.InputError, match="release.position: invalid YAML in the value"):
        square["release.position"] = "[1, 2, 0] ft"  # as in a case file: units go with each number


def plate_dict():
    return {
        "units": "us", "model": "3dof",
        "flowfield": {"type": "uniform", "velocity": ["220 kt", 0, 0]},
        "gravity": [0, -32.174, 0],
        "fragment": {"shape": "square_plate", "length": "5.13 in", "thickness": "1.44 in"},
        "aero": {"model": "flat_plate_empirical", "damping": "0.0166 lbf*ft*s"},
        "release": {"position": ["-0.3 ft", "0.4 ft", 0], "orientation": "145.63 deg"},
        "stop": {"plane": {"axis": "x", "at": "15 ft"}},
        "targets": [{"name": "engine_inlet", "circle": {"center": ["15 ft", "3.5 ft", 0], "diameter": "2.5 ft"}}],
    }


def test_from_dict_is_the_case_its_yaml_gives():
    case = icetraj.Case.from_dict(plate_dict())
    assert case["fragment.length"] == pytest.approx(5.13 * IN, rel=1e-15)
    text = json.dumps(plate_dict())
    assert case.resolved == icetraj.Case.from_yaml(text).resolved
    with pytest.raises(icetraj.InputError, match=r"fragment.thickness: must be > 0, got \"-1\" \(case text:\d+\)"):
        d = plate_dict()
        d["fragment"]["thickness"] = -1
        icetraj.Case.from_dict(d)
    with pytest.raises(icetraj.InputError, match="expected a dict"):
        icetraj.Case.from_dict([1, 2])


def test_a_missing_file_is_named(tmp_path):
    with pytest.raises(icetraj.InputError, match="cannot open case file"):
        icetraj.load_case(tmp_path / "none.yaml")
