"""Tests of racketopt.calibrate.loading and .measurements: bad measurement files and CSV records
give one line with file, line and key (exit code 2, nothing written), the shipped examples load,
and the scaling of a fitted parameter round-trips.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from racketopt import cli
from racketopt.calibrate import load_measurements
from racketopt.config import ConfigError

ROOT = Path(__file__).resolve().parents[2]
MEASUREMENTS = ROOT / "configs" / "measurements"


GOOD_MODEL = """
model: {formulation: paper, contact: unilateral}
fit:
  parameters:
    k1: {lower: 3.0e+4, upper: 3.0e+5}
"""

BAD_FILES = {
    "unknown key": (GOOD_MODEL + "measurements:\n  frequencies:\n    - {value: 220, sigma: 5, colour: red}\n",
                    8, "measurements.frequencies[0].colour"),
    "sigma <= 0": (GOOD_MODEL + "measurements:\n  frequencies:\n    - value: 220\n      sigma: 0.0\n",
                   9, "measurements.frequencies[0].sigma"),
    "negative sigma": (GOOD_MODEL + "measurements:\n  total_mass: {value: 0.3, sigma: -1}\n",
                       7, "measurements.total_mass.sigma"),
    "missing CSV": (GOOD_MODEL + "measurements:\n  time_series:\n    file: missing.csv\n    p: 0.0\n    sigma: 1\n",
                    8, "measurements.time_series.file"),
    "contact time on a linear model": (GOOD_MODEL.replace("unilateral", "linear")
                                       + "measurements:\n  contact_time: {value: 2.1e-3, sigma: 1e-4}\n",
                                       7, "measurements.contact_time"),
    "lower > upper": (GOOD_MODEL.replace("{lower: 3.0e+4, upper: 3.0e+5}", "{lower: 3.0e+5, upper: 3.0e+4}")
                      + "measurements:\n  frequencies: {value: 220, sigma: 5}\n", 5, "fit.parameters.k1.lower"),
    "not a parameter": (GOOD_MODEL.replace("k1:", "k9:") + "measurements:\n  frequencies: {value: 220, sigma: 5}\n",
                        5, "fit.parameters.k9"),
    "mode out of range": (GOOD_MODEL + "measurements:\n  frequencies: {value: 220, sigma: 5, mode: 4}\n",
                          7, "measurements.frequencies.mode"),
    "impact point off the rod": (GOOD_MODEL + "measurements:\n  contact_time: {value: 2e-3, sigma: 1e-4, p: 0.5}\n",
                                 7, "measurements.contact_time.p"),
}


@pytest.mark.parametrize("case", sorted(BAD_FILES))
def test_bad_measurement_files_exit_2_with_one_line(case, tmp_path, capsys):
    text, line, key = BAD_FILES[case]
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    out = tmp_path / "out"
    code = cli.main(["fit", str(path), "--out", str(out)])
    err = capsys.readouterr().err.strip()
    assert code == 2, err
    assert len(err.splitlines()) == 1, err
    assert f"{path}:{line}: {key}:" in err, err
    assert "Traceback" not in err
    assert not out.exists()  # nothing written


def test_bad_csv_content_names_the_csv_file_line_and_column(tmp_path, capsys):
    (tmp_path / "data.csv").write_text("time,signal\n" + "".join(f"{i * 1e-4},{i}\n" for i in range(12))
                                       + "0.0013,oops\n")
    path = tmp_path / "m.yaml"
    path.write_text(GOOD_MODEL + "measurements:\n  time_series: {file: data.csv, p: 0.0, sigma: 1.0}\n")
    with pytest.raises(ConfigError) as exc:
        load_measurements(path)
    assert str(exc.value) == f"{tmp_path / 'data.csv'}:14: signal: not a number: 'oops'"
    code = cli.main(["fit", str(path)])
    assert code == 2
    assert "data.csv:14: signal" in capsys.readouterr().err


def test_shipped_examples_load():
    for path in sorted(MEASUREMENTS.glob("*.yaml")):
        ms = load_measurements(path)
        assert ms.parameters and ms.n_data > 0
        if ms.kind == "lumped":
            assert ms.template is not None  # the lumped examples carry a design for `racketopt solve`
        else:
            assert ms.cfg.kind == "frame"  # the frame's example: its racket is the template's
    ms = load_measurements(MEASUREMENTS / "synthetic_timeseries.yaml")
    assert ms.series[0].t.size == 401 and ms.series[0].scale is None and ms.series[0].shift is None
