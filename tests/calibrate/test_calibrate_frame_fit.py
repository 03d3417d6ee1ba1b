"""The frame's fit (``model.kind: frame`` measurement files): checked against what does not come from it.

- the closed relation of a beam at fixed masses, every frequency proportional to sqrt(EI): a
  frequency-only fit of the EI scale is (f / f_template)², its standard error 2 s sigma / f by the
  delta method, and the second mode moves by the same sqrt;
- a synthetic round trip: measurements made by the frame model at known parameters plus known
  (seeded) noise; the fit recovers the parameters within their standard errors;
- identifiability: a scale and all three region factors (EI = scale x factor) cannot be told apart
  by any data, and the frame's damping has no effect on its undamped frequencies;
- the hand's damping against first-order perturbation theory (a dashpot along the grip).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from racketopt.analysis.frame_study import frame_of
from racketopt.calibrate import load_measurements
from racketopt.calibrate.frame_fit import fit_frame, frame_models, model_values

ROOT = Path(__file__).resolve().parents[2]
PURE_DRIVE = ROOT / "configs" / "rackets" / "babolat_pure_drive_2021.yaml"
#: A small frame: few elements (the checks compare the model with itself or a closed form), samples every
#: 0.05 ms (the contact time is read from them to about 0.01 ms).
SMALL = {"elements": 16, "bending_modes": 4, "window_ms": 20, "samples": 400}


def measurement_file(tmp_path, parameters: dict, measurements: dict, frame: dict | None = None, **fit) -> Path:
    data = {"name": "frame_fit_test", "model": {"kind": "frame", "frame": {**SMALL, **(frame or {})}},
            "template": str(PURE_DRIVE), "fit": {"parameters": parameters, "starts": 1, **fit},
            "measurements": measurements}
    path = tmp_path / "frame.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def quiet(*_args):
    pass


def test_a_frequency_fits_the_ei_scale_by_the_square_root_law(tmp_path):
    f_measured, sigma = 132.0, 2.0
    path = measurement_file(tmp_path, {"stiffness_scale": {"lower": 0.2, "upper": 5.0}},
                            {"frequencies": [{"value": f_measured, "sigma": sigma, "mode": 1, "hand": "free"}]},
                            {"hand": "free"})
    ms = load_measurements(path)
    template = frame_of(ms.cfg).modes.frequencies_hz          # the sheet's frame, EI scale 1
    result = fit_frame(ms, log=quiet)
    s, se = result.estimate("stiffness_scale")
    assert result.status == "converged"
    assert s == pytest.approx((f_measured / template[0]) ** 2, rel=1e-7)
    assert se == pytest.approx(2 * s * sigma / f_measured, rel=1e-3)   # d ln s = 2 d ln f
    # every frequency moves by the same sqrt(s): the second mode was not measured
    assert result.fitted["free_frequencies_hz"][1] == pytest.approx(template[1] * math.sqrt(s), rel=1e-7)
    assert result.identifiable == {"stiffness_scale": True} and not result.warnings


TRUTH = {"stiffness_scale": 0.8, "stiffness_throat": 1.3, "damping_ratio": 0.02, "hand_damping": 90.0}
BOUNDS = {"stiffness_scale": [0.3, 3.0], "stiffness_throat": [0.3, 3.0], "damping_ratio": [0.002, 0.1],
          "hand_damping": [10.0, 500.0]}
#: (kind, item without its value, sigma as a fraction of the value), in the order the file is read
SYNTHETIC = [("frequencies", {"mode": 1, "hand": "free"}, 0.01), ("frequencies", {"mode": 2, "hand": "free"}, 0.01),
             ("frequencies", {"mode": 1, "hand": "held"}, 0.01),
             ("decay_time", {"mode": 1, "hand": "free"}, 0.05), ("decay_time", {"mode": 1, "hand": "held"}, 0.05),
             ("contact_time", {"v0": 20.0, "hand": "held"}, 0.02), ("e_apparent", {"v0": 20.0, "hand": "held"}, 0.02)]


def synthetic_measurements(tmp_path, values, noise):
    meas: dict = {}
    for (kind, item, rel), value, z in zip(SYNTHETIC, values, noise):
        meas.setdefault(kind, []).append({**item, "value": float(value + z * rel * value),
                                          "sigma": float(rel * value)})
    return measurement_file(tmp_path, {k: list(v) for k, v in BOUNDS.items()}, meas)


@pytest.mark.slow
def test_round_trip_recovers_known_parameters_within_their_standard_errors(tmp_path):
    # the measurements the frame model gives at known parameters (the file's layout first, with placeholders)
    exact = synthetic_measurements(tmp_path, [150.0, 400.0, 150.0, 100.0, 30.0, 4.0, 0.4], np.zeros(len(SYNTHETIC)))
    ms = load_measurements(exact)
    truth = np.array([TRUTH[fp.name] for fp in ms.parameters])
    assert [(m.kind, m.hand) for m in ms.measurements] == [(k, item["hand"]) for k, item, _ in SYNTHETIC]
    values = model_values(ms, truth)
    noise = np.random.default_rng(7).standard_normal(len(SYNTHETIC))      # known noise, in sigmas
    ms = load_measurements(synthetic_measurements(tmp_path, values, noise))
    result = fit_frame(ms, log=quiet)
    assert result.status == "converged", result.message
    for i, name in enumerate(result.names):
        est, se = result.estimate(name)
        assert result.identifiable[name], result.warnings
        assert 0 < se < 0.3 * abs(est), (name, est, se)                # determined, not by a tiny error
        assert abs(est - truth[i]) < 2.5 * se, (name, est, truth[i], se)
    # the chi^2 of the estimate is the noise's: at most its own sum of squares (a least-squares minimum)
    assert result.chi2 <= float(noise @ noise) + 1e-6
    # the check of the estimate agrees with the fit's model values (tighter tolerances, more modes)
    for row in result.measurements:
        assert abs(row["normalised_residual"] - row["normalised_residual_verified"]) < 0.1, row


def test_a_scale_and_all_three_region_factors_are_not_identifiable_separately(tmp_path):
    parameters = {"stiffness_scale": [0.3, 3.0], **{f"stiffness_{r}": [0.3, 3.0] for r in ("handle", "throat", "head")}}
    meas = {"frequencies": [{"value": v, "sigma": 3.0, "mode": k + 1, "hand": "free"}
                            for k, v in enumerate((140.0, 400.0, 800.0))]}
    path = measurement_file(tmp_path, parameters, meas, {"hand": "free"}, max_iter=4)  # any point shows it
    result = fit_frame(load_measurements(path), log=quiet)
    # EI = scale x factor: scaling every factor by c and the scale by 1/c changes nothing
    assert not any(result.identifiable.values())
    assert any("not identifiable separately" in w for w in result.warnings), result.warnings
    assert any("under-determined" in w for w in result.warnings)       # 3 numbers for 4 parameters


def test_frequencies_alone_leave_the_damping_undetermined(tmp_path):
    parameters = {"stiffness_scale": [0.3, 3.0], "damping_ratio": [0.001, 0.05]}
    meas = {"frequencies": [{"value": 150.0, "sigma": 3.0, "mode": 1, "hand": "free"},
                            {"value": 420.0, "sigma": 8.0, "mode": 2, "hand": "free"}]}
    result = fit_frame(load_measurements(measurement_file(tmp_path, parameters, meas, {"hand": "free"})), log=quiet)
    assert result.identifiable == {"stiffness_scale": True, "damping_ratio": False}
    assert any(w.startswith("damping_ratio is not identifiable") for w in result.warnings), result.warnings
    row = next(r for r in result.parameter_rows() if r["name"] == "damping_ratio")
    assert math.isinf(row["standard_error"]) and "do not determine" in row["message"]


def test_the_hands_damping_is_first_order_perturbation_theory(tmp_path):
    # a weak dashpot c along the grip [a, b] (a spring of 100 N/m, no structural damping) damps mode 1 by
    # zeta = c / (b - a) * integral over the grip of phi1(x)^2 / (2 omega1), phi1 the free frame's mass-normalised mode
    c = 5.0
    path = measurement_file(tmp_path, {"hand_damping": [1.0, 100.0]},
                            {"decay_time": [{"value": 100.0, "sigma": 10.0, "mode": 1, "hand": "held"}]},
                            {"hand": "held", "damping_ratio": 0.0, "hand_stiffness": 100.0})
    ms = load_measurements(path)
    model = frame_models(ms, np.array([c]))["held"]
    grip = model.grip
    x = np.linspace(grip.start, grip.end, 2001)
    phi = model.modes.at(x)[:, 2]
    omega = model.modes.omega[2]
    zeta = c / (grip.end - grip.start) * np.trapezoid(phi ** 2, x) / (2 * omega)
    f, z = model.held_modes()
    assert z[0] == pytest.approx(zeta, rel=0.02)
    assert model_values(ms, np.array([c]))[0] == pytest.approx(1e3 / (z[0] * 2 * np.pi * f[0]), rel=1e-12)
