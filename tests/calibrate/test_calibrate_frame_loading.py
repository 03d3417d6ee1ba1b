"""Frame measurement files (``model.kind: frame``): every bad file is one line naming file, line and key,
exit 2, nothing written, before any fit.

Each bad file is written out in full with the offending line marked ``#<-``; the line the error
must name is found from that mark, not from the code's answer.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from racketopt import cli
from racketopt.calibrate import load_measurements
from racketopt.calibrate.frame_measurements import FrameMeasurementSet

ROOT = Path(__file__).resolve().parents[2]
PURE_DRIVE = ROOT / "configs" / "rackets" / "babolat_pure_drive_2021.yaml"

GOOD = textwrap.dedent(f"""\
    name: frame_loading
    model:
      kind: frame
      frame: {{hand: held, elements: 16}}
    template: {PURE_DRIVE}
    fit:
      parameters:
        stiffness_scale: {{lower: 0.3, upper: 3.0}}
        damping_ratio: [0.001, 0.05]
    measurements:
      frequencies:
        - {{value: 132, sigma: 3, mode: 1, hand: free}}
      contact_time:
        - {{value: 3.8, sigma: 0.2, v0: 20, from_tip_cm: 17}}
    """)


def edit(old: str, new: str, text: str = GOOD) -> str:
    assert text.count(old) == 1, old
    return text.replace(old, new)


def test_the_good_file_loads_in_bench_units(tmp_path):
    path = tmp_path / "good.yaml"
    path.write_text(GOOD)
    ms = load_measurements(path)
    assert isinstance(ms, FrameMeasurementSet) and ms.kind == "frame"
    assert ms.cfg.kind == "frame" and ms.cfg.frame.elements == 16 and ms.cfg.frame.hand == "held"
    freq, contact = ms.measurements
    assert (freq.kind, freq.value, freq.unit, freq.hand, freq.mode) == ("frequencies", 132.0, "Hz", "free", 1)
    assert (contact.kind, contact.value, contact.unit, contact.hand, contact.v0, contact.from_tip_cm) == \
        ("contact_time", 3.8, "ms", "held", 20.0, 17.0)
    # starts: the template's frame (EI scale 1, the setup's damping)
    assert [(p.name, p.start, p.log) for p in ms.parameters] == [("stiffness_scale", 1.0, True),
                                                                  ("damping_ratio", 0.005, True)]


# (case, the file with its bad line marked, the key the error names, a word the message holds)
BAD = [
    ("contact time in seconds", edit("{value: 3.8, sigma: 0.2, v0: 20", "{value: 0.0038, sigma: 0.0002, v0: 20")
     .replace("from_tip_cm: 17}}", "from_tip_cm: 17}}  #<-"), "measurements.contact_time[0].value", "in ms"),
    ("unknown parameter", edit("    damping_ratio: [0.001, 0.05]\n", "    k1: [1, 2]  #<-\n"), "fit.parameters.k1",
     "fittable"),
    ("bound beyond the model's range", edit("stiffness_scale: {lower: 0.3, upper: 3.0}",
                                            "stiffness_scale: {lower: 0.3, upper: 30.0}  #<-"),
     "fit.parameters.stiffness_scale.upper", "10"),
    ("hand without a hand-held measurement",
     edit("    damping_ratio: [0.001, 0.05]\n", "    hand_damping: [10, 100]  #<-\n").replace(
         "from_tip_cm: 17}", "from_tip_cm: 17, hand: free}"), "fit.parameters.hand_damping", "hand"),
    ("a lumped key in model", edit("  kind: frame\n", "  kind: frame\n  formulation: paper  #<-\n"),
     "model.formulation", "lumped"),
    ("a signal record", edit("  contact_time:\n",
                             "  time_series: {file: x.csv, p: 0, sigma: 1}  #<-\n  contact_time:\n"),
     "measurements.time_series", "signal"),
    ("the racket mass", edit("  contact_time:\n", "  total_mass: {value: 0.318, sigma: 0.001}  #<-\n  contact_time:\n"),
     "measurements.total_mass", "spec sheet"),
    ("no template", edit(f"template: {PURE_DRIVE}\n", ""), "template", "required"),
    ("off the strung face", edit("from_tip_cm: 17}", "from_tip_cm: 40}  #<-"),
     "measurements.contact_time[0].from_tip_cm", "strung face"),
    ("mode beyond the kept modes", edit("mode: 1, hand: free}", "mode: 9, hand: free}  #<-"),
     "measurements.frequencies[0].mode", "bending_modes"),
    ("the same mode twice", edit("    - {value: 132, sigma: 3, mode: 1, hand: free}\n",
                                 "    - {value: 132, sigma: 3, mode: 1, hand: free}\n"
                                 "    - {value: 135, sigma: 3, mode: 1, hand: free}  #<-\n"),
     "measurements.frequencies[1].mode", "twice"),
    ("no speed", edit("v0: 20, from_tip_cm: 17}", "from_tip_cm: 17}  #<-"), "measurements.contact_time[0]", "v0"),
    ("a speed the frame does not take", edit("v0: 20, from_tip_cm: 17}", "v0: 200, from_tip_cm: 17}  #<-"),
     "measurements.contact_time[0].v0", "80"),
    ("a bad model.frame key", edit("frame: {hand: held, elements: 16}", "frame: {hand: held, elements: 4}  #<-"),
     "model.frame.elements", "8"),
    ("a sigma of zero", edit("{value: 132, sigma: 3,", "{value: 132, sigma: 0,").replace(
        "hand: free}\n", "hand: free}  #<-\n", 1), "measurements.frequencies[0].sigma", ""),
    ("a lumped fit key", edit("    damping_ratio: [0.001, 0.05]\n",
                              "    damping_ratio: [0.001, 0.05]\n  dt: 1.0e-5  #<-\n"),
     "fit.dt", "allowed"),
]


@pytest.mark.parametrize("case, text, key, word", BAD, ids=[c[0] for c in BAD])
def test_a_bad_frame_file_is_one_line_exit_2_nothing_written(case, text, key, word, tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    out = tmp_path / "out"
    code = cli.main(["fit", str(path), "--out", str(out)])
    err = capsys.readouterr().err.strip()
    assert code == 2, err
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    marks = [i + 1 for i, line in enumerate(text.splitlines()) if "#<-" in line]
    where = f"{path}:{marks[0]}: " if marks else f"{path}: "
    assert f"{where}{key}:" in err or (not marks and f": {key}:" in err), err
    assert word in err, err
    assert not out.exists()


def test_a_lumped_file_with_a_frame_template_points_to_the_frames_fit(tmp_path, capsys):
    frame_cfg = tmp_path / "frame.yaml"
    text = PURE_DRIVE.read_text()
    assert "\n  kind: frame " in text  # the catalogue's files are frame configs
    frame_cfg.write_text(text)
    path = tmp_path / "lumped.yaml"
    path.write_text(textwrap.dedent(f"""\
        name: lumped_with_frame
        model: {{formulation: paper, contact: unilateral}}
        fit: {{parameters: {{k1: [3.0e+4, 3.0e+5]}}}}
        measurements:
          frequencies: {{value: 220, sigma: 10}}
        template: {frame_cfg}  #<-
        """))
    code = cli.main(["fit", str(path), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and f"{path}:6: template:" in err and "model.kind: frame" in err, err
