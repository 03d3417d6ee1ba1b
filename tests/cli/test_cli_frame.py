"""The frame model through the command line (``--model frame``, ``--v0``, ``--from-tip-cm``), in process.

Checked against what does not come from the run: the config's spec sheet (318 g, 32.99 cm,
320 kg cm², RA 71), the strung face of docs/racket.md (its top 1 cm below the tip, an oval head of
length 2 sqrt(1.3 A / pi)), the parallel-axis theorem, beam theory (mode k of a free-free beam has
k + 1 nodes) and the ball tests (restitution on a clamped racket at most 0.85, Kawazoe's contact
times), and between the outputs of one run (the refined sweet spots against the curve they refine).
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from racketopt.cli import main

ROOT = Path(__file__).resolve().parents[2]
CONFIG = ROOT / "configs" / "rackets" / "babolat_pure_drive_2021.yaml"
SHEET = yaml.safe_load(CONFIG.read_text())["racket"]
#: The racket's length: the file gives none, so the default of docs/racket.md, 27 in.
LENGTH_CM = 27 * 2.54
#: The strung face [cm from the tip]: from 1 cm below the tip down the length of an oval head of the sheet's area.
FACE_TOP_CM = 1.0
FACE_BOTTOM_CM = FACE_TOP_CM + 2 * math.sqrt(1.3 * SHEET["head_size_in2"] * 2.54 ** 2 / math.pi)
#: The ball on a head-clamped racket returns at most 0.85 of its speed (Kawazoe, src/racketopt/data/ball_tests.csv):
#: a stationary racket that recoils and vibrates returns less.
CLAMPED_COR_MAX = 0.85
#: The documented defaults of model.frame (src/racketopt/config/frame_section.py's table).
DEFAULT_SETUP = {"hand": "held", "elements": 34, "bending_modes": 6, "damping_ratio": 0.005,
                 "stiffness_factors": [1.0, 1.0, 1.0], "window": 0.030, "samples": 1500, "rtol": 1e-7, "atol": 1e-10,
                 "contact": "collocation", "hand_stiffness": 2.0e4, "hand_damping": 60.0}


def strict_json(text: str):
    """JSON that may not hold NaN or Infinity (a result file never does)."""
    def refuse(token):
        raise AssertionError(f"{token} in a result file")
    return json.loads(text, parse_constant=refuse)


def read_csv(path: Path) -> dict[str, np.ndarray]:
    text = path.read_text()
    assert "nan" not in text.lower() and "inf" not in text.lower()
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    data = np.array(rows[1:], dtype=float)               # an empty cell (a ball that had not left) fails here
    return dict(zip(rows[0], data.T))


def numbers(obj):
    """Every number in a JSON value."""
    if isinstance(obj, dict):
        return [x for v in obj.values() for x in numbers(v)]
    if isinstance(obj, list):
        return [x for v in obj for x in numbers(v)]
    return [obj] if isinstance(obj, (int, float)) and not isinstance(obj, bool) else []


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_sweep_covers_the_strung_face_and_finds_three_sweet_spots(workdir, capsys):
    assert main(["sweep", str(CONFIG), "--model", "frame", "--v0", "15"]) == 0
    out = workdir / "results" / "babolat_pure_drive_2021" / "sweep"
    assert {"sweep.csv", "summary.json", "sweet_spots.png"} <= {p.name for p in out.iterdir()}
    assert "three sweet spots" in capsys.readouterr().out

    c = read_csv(out / "sweep.csv")
    assert {"from_tip_cm", "from_butt_cm", "vibration_rms_m_s", "shock_m_s2", "e_apparent", "contact_time_ms"} <= set(c)
    tip = np.sort(c["from_tip_cm"])
    assert tip[0] == pytest.approx(FACE_TOP_CM, abs=1e-6) and tip[-1] == pytest.approx(FACE_BOTTOM_CM, abs=1e-6)
    assert np.allclose(np.diff(tip), np.diff(tip)[0])                   # evenly over the face
    assert np.allclose(c["from_tip_cm"] + c["from_butt_cm"], LENGTH_CM)
    assert np.all(c["vibration_rms_m_s"] > 0) and np.all(c["shock_m_s2"] > 0)
    assert np.all((c["e_apparent"] > -1) & (c["e_apparent"] < CLAMPED_COR_MAX))   # the ball gains no speed
    # contact times between Kawazoe's 3.8 ms at 20 m/s and about 5 ms at 7 m/s (docs/frame.md), with room
    assert np.all((c["contact_time_ms"] > 3.0) & (c["contact_time_ms"] < 6.0))

    s = strict_json((out / "summary.json").read_text())
    assert s["status"] == "ok" and s["model"] == "frame" and s["v0_m_s"] == 15
    spots = s["sweet_spots"]
    columns = {"vibration": "vibration_rms_m_s", "shock": "shock_m_s2", "power": "e_apparent"}
    step = tip[1] - tip[0]
    for name, column in columns.items():
        spot = spots[name]
        assert FACE_TOP_CM <= spot["from_tip_cm"] <= FACE_BOTTOM_CM
        assert spot["from_tip_cm"] + spot["from_butt_cm"] == pytest.approx(LENGTH_CM)
        # the refined extremum lies within a grid step of the curve's best sample, and is no worse than it
        curve = c[column]
        best = np.argmax(curve) if name == "power" else np.argmin(curve)
        assert abs(spot["from_tip_cm"] - c["from_tip_cm"][best]) <= step * (1 + 1e-9)
        assert (spot["value"] >= curve[best] - 1e-12) if name == "power" else (spot["value"] <= curve[best] + 1e-12)
    # the vibration spot is the node of the first mode (Brody; Cross 1999)
    assert spots["vibration"]["from_tip_cm"] == pytest.approx(spots["node_mode_1"]["from_tip_cm"], abs=0.5)
    model = s["provenance"]["model"]
    assert model["kind"] == "frame" and close(model["setup"], DEFAULT_SETUP)
    assert model["integrator"].startswith("exponential collocation")


def test_simulate_at_a_point_from_the_tip(workdir, capsys):
    assert main(["simulate", str(CONFIG), "--model", "frame", "--from-tip-cm", "17", "--v0", "20"]) == 0
    assert "17.0 cm from the tip" in capsys.readouterr().out
    out = workdir / "results" / "babolat_pure_drive_2021" / "simulate"
    s = strict_json((out / "summary.json").read_text())
    assert s["status"] == "ok" and s["model"] == "frame" and s["v0_m_s"] == 20
    assert s["from_tip_cm"] == pytest.approx(17) and s["from_butt_cm"] == pytest.approx(LENGTH_CM - 17)
    summary = {k: v for k, v in s.items() if k != "provenance"}
    for key in ("contact_time_ms", "e_apparent", "rebound_speed_m_s", "peak_force_N", "handle_vibration_rms_m_s",
                "shock_m_s2"):
        assert isinstance(summary[key], float) and math.isfinite(summary[key]), key
    assert all(math.isfinite(x) for x in numbers(summary))
    assert s["note"] is None                                        # the ball left within the window
    assert s["rebound_speed_m_s"] == pytest.approx(s["e_apparent"] * 20)
    assert -1 < s["e_apparent"] < CLAMPED_COR_MAX and s["peak_force_N"] > 0
    assert 2.5 < s["contact_time_ms"] < 5.0                           # Kawazoe: 3.8 ms at 20 m/s, clamped
    ts = read_csv(out / "timeseries.csv")
    t = ts["t"]                                                       # 1500 intervals over 30 ms (the defaults)
    assert t.size == 1501 and t[0] == 0 and t[-1] == pytest.approx(0.030)
    assert all(np.all(np.isfinite(v)) for v in ts.values())


def test_spec_json_is_the_spec_sheet(capsys):
    assert main(["spec", str(CONFIG), "--model", "frame", "--json"]) == 0
    spec = strict_json(capsys.readouterr().out)
    sheet = SHEET["spec"]
    assert spec["model"] == "frame"
    assert spec["mass_g"] == pytest.approx(sheet["mass_g"], abs=1e-6)
    assert spec["balance_cm"] == pytest.approx(sheet["balance_cm"], abs=1e-6)
    assert spec["swingweight_kgcm2"] == pytest.approx(sheet["swingweight_kgcm2"], abs=1e-6)
    assert spec["ra"] == pytest.approx(sheet["ra"], abs=1e-4)
    # the parallel-axis theorem: recoilweight = swingweight - m (balance - 10 cm)^2 (docs/racket.md, section 2)
    m, b = sheet["mass_g"] / 1e3, sheet["balance_cm"]
    assert spec["recoilweight_kgcm2"] == pytest.approx(sheet["swingweight_kgcm2"] - m * (b - 10) ** 2, abs=1e-6)
    assert spec["points_head_light"] == pytest.approx((LENGTH_CM / 2 - b) / (2.54 / 8), abs=1e-6)  # about 4 pts HL
    f = np.array(spec["frequencies_hz"])
    assert f.size == 3 and np.all(np.diff(f) > 0) and np.all(np.diff(spec["frequencies_hand_held_hz"]) > 0)
    # the RA -> frequency regression of docs/racket.md (f = 2.69 RA - 27.7, RMSE about 6 Hz), within 3 RMSE
    assert f[0] == pytest.approx(2.69 * sheet["ra"] - 27.7, abs=18)
    assert 10 < spec["node_from_tip_cm"] < 20
    for name in ("vibration", "shock", "power"):
        assert FACE_TOP_CM <= spec["sweet_spots"][name]["from_tip_cm"] <= FACE_BOTTOM_CM


def test_modes_prints_a_table_and_draws_the_shapes(tmp_path, capsys):
    out = tmp_path / "modes"
    assert main(["modes", str(CONFIG), "--model", "frame", "--out", str(out)]) == 0
    assert (out / "modes.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert {p.name for p in out.iterdir() if not p.name.startswith(".")} == {"modes.png"}
    lines = capsys.readouterr().out.splitlines()
    header = next(i for i, line in enumerate(lines) if "free frame [Hz]" in line)
    rows = [line.split(None, 4) for line in lines[header + 1:] if line.split() and line.split()[0].isdigit()]
    assert [int(r[0]) for r in rows] == [1, 2, 3, 4]
    free = np.array([float(r[1]) for r in rows])
    assert np.all(np.diff(free) > 0)
    # a free-free beam of any smooth section: f2/f1 near the uniform beam's (7.853/4.730)^2 = 2.757
    assert 2.6 < free[1] / free[0] < 3.1
    for k, r in enumerate(rows, start=1):
        nodes = [float(x) for x in r[4].split(",")]
        assert len(nodes) == k + 1                                    # mode k of a free-free beam: k + 1 nodes
        assert all(0 < x < LENGTH_CM for x in nodes)
    assert 10 < min(float(x) for x in rows[0][4].split(",")) < 20     # mode 1's node in the head


def test_lumped_from_tip_cm_is_the_equivalent_p(tmp_path, capsys):
    # docs/racket.md, section 1: the paper formulation puts the tip at the k2 end and G l1 below it (the sheet keeps
    # the paper's l1 = 0.2 m), and from_butt = G - p, so p = G - (L - from_tip) = from_tip - l1 = -3 cm
    length, l1 = LENGTH_CM / 100, 0.2
    p = (length - l1) - (length - 0.17)
    lumped = ["--model", "lumped"]  # the catalogue says kind: frame
    assert main(["simulate", str(CONFIG), *lumped, "--from-tip-cm", "17", "--out", str(tmp_path / "tip")]) == 0
    assert main(["simulate", str(CONFIG), *lumped, "--p", repr(p), "--out", str(tmp_path / "p")]) == 0
    capsys.readouterr()
    by_tip, by_p = (strict_json((tmp_path / d / "summary.json").read_text()) for d in ("tip", "p"))
    assert by_tip["p"] == pytest.approx(-0.03, abs=1e-12) and by_tip["p_from_tip_cm"] == pytest.approx(17)
    by_tip.pop("provenance"), by_p.pop("provenance")
    assert close(by_tip, by_p)


def close(a, b) -> bool:
    """The same JSON value, numbers to 1e-6: CVODES (rtol 1e-8) may step differently for p's last bits."""
    if isinstance(a, dict):
        return isinstance(b, dict) and set(a) == set(b) and all(close(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(close(x, y) for x, y in zip(a, b))
    if numbers(a):
        return b == pytest.approx(a, rel=1e-6, abs=1e-12)
    return a == b


# ------------------------------------------------------------ validate: which model a config runs on, and why

#: The catalogue Pure Drive's spec sheet with no model section: ``{model}`` to fill in.
SHEET_ONLY = "name: sheet_only\n{model}racket: " + json.dumps(SHEET) + "\n"


@pytest.mark.parametrize("model, words", [
    ("", "frame model (a spec sheet without model.kind)"),
    ("model: {kind: frame}\n", "frame model (model.kind: frame)"),
    ("model: {kind: lumped}\n", "lumped model (model.kind: lumped)"),
    ("model: {formulation: paper}\n",
     "lumped model (model.formulation is the lumped model's; model.kind: frame for the frame)"),
    ("model: {params: {v0: 25.0, c: 2.0}}\n",
     "lumped model (model.params.c is the lumped model's; model.kind: frame for the frame)"),
])
def test_validate_says_which_model_a_config_runs_on_and_why(tmp_path, capsys, model, words):
    path = tmp_path / "racket.yaml"
    path.write_text(SHEET_ONLY.replace("{model}", model))
    assert main(["validate", str(path)]) == 0
    assert f"racket.yaml: ok; {words}; " in capsys.readouterr().out


def test_validate_says_a_config_without_a_sheet_is_lumped_for_want_of_one(tmp_path, capsys):
    sheet = {k: v for k, v in SHEET.items() if k != "spec"}
    path = tmp_path / "plain.yaml"
    path.write_text("name: plain\nmodel: {formulation: paper}\nracket: " + json.dumps(sheet) + "\n")
    assert main(["validate", str(path)]) == 0
    assert "plain.yaml: ok; lumped model (no spec sheet: the frame model needs racket.spec); " \
        in capsys.readouterr().out


def test_validate_of_every_catalogue_config_names_the_frame_model(capsys):
    # issue 21: the catalogue runs on the frame model (its lumped keys are kept for --model lumped)
    paths = sorted((ROOT / "configs" / "rackets").glob("*.yaml"))
    assert len(paths) == 8
    for path in paths:
        assert main(["validate", str(path)]) == 0
        assert f"{path.name}: ok; frame model (model.kind: frame); racket held" in capsys.readouterr().out


def test_the_shipped_study_on_the_catalogue_runs_on_the_frame(tmp_path, capsys):
    # configs/studies/pure_drive_face.yaml: the catalogue frame (kind: frame) as the base, impacts across the
    # face by simulation.from_tip_cm; made tiny (two impacts, a short window), each case is the frame's own impact
    from racketopt.analysis.frame_study import frame_impact
    from racketopt.batch import load_study

    data = yaml.safe_load((ROOT / "configs" / "studies" / "pure_drive_face.yaml").read_text())
    data["base"] = str(CONFIG)
    data["design"]["grid"]["simulation.from_tip_cm"] = [12.0, 20.0]
    data["changes"] = {"model.frame.window_ms": 20, "model.frame.samples": 400}
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(data))
    assert main(["batch", str(path), "--out", str(tmp_path / "out"), "--workers", "0"]) == 0, capsys.readouterr().err
    assert "2 of 2 cases finished: 2 ok" in capsys.readouterr().out
    rows = [json.loads(line) for line in (tmp_path / "out" / "results.jsonl").read_text().splitlines()]
    study = load_study(path)
    assert len(rows) == len(study.cases) == 2
    for case, row in zip(study.cases, sorted(rows, key=lambda r: r["index"])):
        cfg = study.base.with_changes(case.changes)
        assert cfg.kind == row["model"] == "frame"
        assert row["outputs"]["impact_from_tip_cm"] == pytest.approx(case.changes["simulation.from_tip_cm"])
        _runs, m = frame_impact(cfg, cfg.racket.geometry.length - case.changes["simulation.from_tip_cm"] / 100)
        assert row["outputs"]["e_apparent"] == pytest.approx(float(m.e_apparent[0]), rel=1e-9)


def test_an_optimal_frame_solve_with_no_recipe_to_build_exits_3(tmp_path, monkeypatch, capsys):
    """As on the lumped model (issue 22, item 7): an optimum whose bench steps hold no constraint
    set leaves nothing to build, so the command fails (exit 3) and says why on stderr."""
    from racketopt.optimize import frame_outputs, frame_solve

    record = {"status": "optimal", "ipopt_status": "Solve_Succeeded", "written": ["result.json"],
              "recipe": {"usable": False, "not_usable_because": "no 0.5 g step holds swingweight_kgcm2"}}
    monkeypatch.setattr(frame_solve, "solve_frame", lambda cfg, space: None)
    monkeypatch.setattr(frame_outputs, "write_frame_solve", lambda cfg, result, out, explain=None: record)
    monkeypatch.setattr(frame_outputs, "frame_solve_lines", lambda rec: ["NO RECIPE TO BUILD: ..."])
    argv = ["solve", str(ROOT / "configs" / "frame_worst_vibration_pure_drive.yaml"), "--out", str(tmp_path / "out")]
    assert main(argv) == 3
    assert "no recipe to build: no 0.5 g step holds swingweight_kgcm2" in capsys.readouterr().err
    record["recipe"]["usable"] = True
    assert main(argv) == 0



def test_simulate_and_sweep_read_the_config_s_own_point_and_points(workdir, capsys):
    """The config's simulation.from_tip_cm and sweep.points hold on the frame as in a batch study (they were
    ignored: simulate always hit the centre of the strings, sweep always took 81 points)."""
    data = yaml.safe_load(CONFIG.read_text())
    data["model"]["kind"] = "frame"
    data["model"]["frame"] = {"elements": 16, "bending_modes": 4, "samples": 300}
    data["simulation"] = {"from_tip_cm": 12.5}
    data["sweep"] = {"points": 21}
    path = workdir / "own.yaml"
    path.write_text(yaml.safe_dump(data))
    assert main(["simulate", str(path)]) == 0
    s = strict_json((workdir / "results" / "babolat_pure_drive_2021" / "simulate" / "summary.json").read_text())
    assert s["from_tip_cm"] == pytest.approx(12.5)
    assert main(["simulate", str(path), "--from-tip-cm", "20"]) == 0        # the flag wins over the file
    s = strict_json((workdir / "results" / "babolat_pure_drive_2021" / "simulate" / "summary.json").read_text())
    assert s["from_tip_cm"] == pytest.approx(20)
    assert main(["sweep", str(path)]) == 0
    curve = read_csv(workdir / "results" / "babolat_pure_drive_2021" / "sweep" / "sweep.csv")
    assert curve["from_tip_cm"].size == 21
    assert np.allclose(np.diff(curve["from_tip_cm"]), np.diff(curve["from_tip_cm"])[0])   # evenly over the face
