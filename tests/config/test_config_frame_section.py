"""``model.kind`` and ``model.frame``: defaults, and every bad value refused in one line naming its key.

Each bad config is written out in full; the line the error must name is marked ``#<-`` in the
text and found from that mark (as in test_config_schema.py), not from the code's answer.
"""

from __future__ import annotations

import textwrap

import pytest

from racketopt.config import ConfigError, loads
from racketopt.config.frame_section import FrameSetup, lumped_mark

SOURCE = "frame.yaml"

#: The shipped Pure Drive's spec sheet (configs/rackets/babolat_pure_drive_2021.yaml) on the frame model.
BASE = textwrap.dedent("""\
    name: frame_section
    model:
      kind: frame
      params: {v0: 25.0}
    racket:
      head_size_in2: 100
      pattern: 16x19
      string_tension_lb: 55
      spec: {mass_g: 318, balance_cm: 32.99, swingweight_kgcm2: 320, ra: 71}
    """)
#: A lumped racket without a spec sheet: the paper's parameters on a racket's geometry.
NO_SHEET = textwrap.dedent("""\
    name: no_sheet
    model:
      kind: frame  #<-
    racket: {length_cm: 68.58, head_size_in2: 100}
    """)


def edit(old: str, new: str, text: str = BASE) -> str:
    assert text.count(old) == 1, old
    return text.replace(old, new)


def framed(body: str, kind: str = "  kind: frame\n") -> str:
    """BASE with ``model.frame`` given by ``body`` (its lines indented under ``frame:``)."""
    lines = "".join(f"    {line}\n" for line in body.splitlines())
    return edit("  kind: frame\n", f"{kind}  frame:\n{lines}")


def marked_line(text: str) -> int:
    lines = [i + 1 for i, line in enumerate(text.splitlines()) if "#<-" in line]
    assert len(lines) == 1
    return lines[0]


def refused(text: str) -> ConfigError:
    with pytest.raises(ConfigError) as info:
        loads(text, source=SOURCE)
    exc = info.value
    message = str(exc)
    assert "\n" not in message and message.startswith(f"{SOURCE}:"), message
    return exc


def test_a_spec_sheet_without_a_kind_gets_the_frame_model():
    cfg = loads(edit("  kind: frame\n", ""), source=SOURCE)
    assert cfg.kind == "frame" and cfg.frame == FrameSetup()
    assert cfg.frame == loads(BASE, source=SOURCE).frame


@pytest.mark.parametrize("old, new", [
    ("  kind: frame\n", "  formulation: paper\n"), ("  kind: frame\n", "  contact: linear\n"),
    ("  kind: frame\n", "  contact_smoothing: 1.0e-4\n"),
    ("  kind: frame\n", "  contact: unilateral\n  ball_restitution: 0.83\n"),
    ("  kind: frame\n  params: {v0: 25.0}\n", "  params: {v0: 25.0, c: 2.0}\n"),
    ("name: frame_section\n", "name: frame_section\nsimulation: {duration: 0.01, samples: 1001, window: 0.005}\n"),
    ("name: frame_section\n", "name: frame_section\nsweep: {points: 11, p_min: -0.1}\n")])
def test_a_spec_sheet_with_a_key_of_the_lumped_model_stays_lumped(old, new):
    # the frame model reads none of these (its integrator and sweep are model.frame's and its face's)
    text = edit(old, new) if "kind" in old else edit("  kind: frame\n", "", edit(old, new))
    cfg = loads(text, source=SOURCE)
    assert cfg.kind == "lumped" and cfg.frame is None


@pytest.mark.parametrize("design", [
    "design:\n  objective: {name: min_peak, p: 0.0}\n  variables: {k2: [1.0e+5, 3.0e+5]}\n",
    "design:\n  objective: {name: min_peak, p: 0.0}\n  variables: {string_tension_lb: [45, 60]}\n",
])
def test_a_spec_sheet_with_a_lumped_design_problem_stays_lumped(design):
    cfg = loads(edit("  kind: frame\n", "") + design, source=SOURCE)
    assert cfg.kind == "lumped" and cfg.design is not None and cfg.frame_design is None


def test_without_a_spec_sheet_a_config_without_a_kind_is_lumped():
    cfg = loads(edit("  kind: frame  #<-\n", "", NO_SHEET), source=SOURCE)
    assert cfg.kind == "lumped" and cfg.frame is None


def test_an_explicit_kind_wins_over_the_rule():
    # lumped on a bare spec sheet; frame beside the lumped model's keys (a catalogue file's, for --model lumped)
    assert loads(edit("  kind: frame\n", "  kind: lumped\n"), source=SOURCE).kind == "lumped"
    text = edit("  kind: frame\n", "  kind: frame\n  formulation: paper\n  contact: unilateral\n"
                "  ball_restitution: 0.83\n")
    assert loads(text, source=SOURCE).kind == "frame"


def test_kind_frame_takes_the_documented_defaults():
    cfg = loads(BASE, source=SOURCE)
    assert cfg.kind == "frame"
    # the module's table (and docs/frame.md: 34 elements of 2 cm, a hand over the handle)
    assert cfg.frame == FrameSetup(hand="held", elements=34, bending_modes=6, damping_ratio=0.005,
                                   stiffness_factors=(1.0, 1.0, 1.0), window=0.030, samples=1500, rtol=1e-7,
                                   atol=1e-10)


def test_a_frame_section_is_read_key_by_key():
    cfg = loads(framed("hand: free\nelements: 40\nbending_modes: 8\ndamping_ratio: 0.01\n"
                       "stiffness_factors: {throat: 1.2}\nwindow_ms: 40\nsamples: 4000\nrtol: 1.0e-8\natol: 1.0e-11\n"
                       "hand_stiffness: 3.0e+4\nhand_damping: 45"), source=SOURCE)
    assert cfg.frame == FrameSetup(hand="free", elements=40, bending_modes=8, damping_ratio=0.01,
                                   stiffness_factors=(1.0, 1.2, 1.0), window=0.040, samples=4000, rtol=1e-8,
                                   atol=1e-11, hand_stiffness=3.0e4, hand_damping=45.0)


def test_the_hands_totals_reach_the_grip():
    from racketopt.analysis.frame_study import frame_of

    default = frame_of(loads(BASE, source=SOURCE)).grip
    assert (default.stiffness, default.damping) == (2.0e4, 60.0)   # docs/frame.md, section 3
    grip = frame_of(loads(framed("hand_stiffness: 3.0e+4\nhand_damping: 45"), source=SOURCE)).grip
    assert (grip.stiffness, grip.damping) == (3.0e4, 45.0)


@pytest.mark.parametrize("text", [NO_SHEET, edit("racket: {length_cm: 68.58, head_size_in2: 100}\n", "", NO_SHEET)],
                         ids=["racket without spec", "no racket"])
def test_frame_without_a_spec_sheet_names_model_kind(text):
    exc = refused(text)
    assert exc.key == "model.kind" and exc.line == marked_line(text)
    assert "spec sheet" in exc.message


def test_an_unknown_kind_is_refused():
    text = edit("  kind: frame\n", "  kind: flexible  #<-\n")
    exc = refused(text)
    assert exc.key == "model.kind" and exc.line == marked_line(text) and "lumped, frame" in exc.message


# (case, the model.frame section with its bad line marked, the key the error names)
BAD = [
    ("frame not a mapping", None, "model.frame"),
    ("unknown key", "elements: 34\nmodes: 6  #<-", "model.frame.modes"),
    ("hand not a choice", "hand: left  #<-", "model.frame.hand"),
    ("hand a number", "hand: 1  #<-", "model.frame.hand"),
    ("contact not a choice", "contact: rk4  #<-", "model.frame.contact"),
    ("contact a number", "contact: 2  #<-", "model.frame.contact"),
    ("elements below 8", "elements: 7  #<-", "model.frame.elements"),
    ("elements above 200", "elements: 201  #<-", "model.frame.elements"),
    ("elements 1e9", "elements: 1.0e+9  #<-", "model.frame.elements"),
    ("elements fractional", "elements: 34.5  #<-", "model.frame.elements"),
    ("elements text", "elements: many  #<-", "model.frame.elements"),
    ("elements boolean", "elements: yes  #<-", "model.frame.elements"),
    ("bending_modes 0", "bending_modes: 0  #<-", "model.frame.bending_modes"),
    ("bending_modes above 30", "elements: 40\nbending_modes: 31  #<-", "model.frame.bending_modes"),
    ("bending_modes fractional", "bending_modes: 2.5  #<-", "model.frame.bending_modes"),
    ("bending_modes beyond the elements", "elements: 8\nbending_modes: 9  #<-", "model.frame.bending_modes"),
    ("damping_ratio negative", "damping_ratio: -0.01  #<-", "model.frame.damping_ratio"),
    ("damping_ratio above 0.5", "damping_ratio: 0.6  #<-", "model.frame.damping_ratio"),
    ("damping_ratio nan", "damping_ratio: .nan  #<-", "model.frame.damping_ratio"),
    ("damping_ratio text", "damping_ratio: light  #<-", "model.frame.damping_ratio"),
    ("stiffness_factors a list", "stiffness_factors: [1, 1, 1]  #<-", "model.frame.stiffness_factors"),
    ("stiffness_factors unknown region", "stiffness_factors: {head: 1.0, rim: 1.1}  #<-",
     "model.frame.stiffness_factors.rim"),
    ("stiffness factor below 0.1", "stiffness_factors: {head: 0.05}  #<-", "model.frame.stiffness_factors.head"),
    ("stiffness factor above 10", "stiffness_factors: {throat: 11}  #<-", "model.frame.stiffness_factors.throat"),
    ("stiffness factor text", "stiffness_factors: {handle: stiff}  #<-", "model.frame.stiffness_factors.handle"),
    ("stiffness factor infinite", "stiffness_factors: {handle: .inf}  #<-", "model.frame.stiffness_factors.handle"),
    ("window_ms 0", "window_ms: 0  #<-", "model.frame.window_ms"),
    ("window_ms shorter than a slow contact", "window_ms: 19  #<-", "model.frame.window_ms"),
    ("window_ms above 500", "window_ms: 501  #<-\nsamples: 2500", "model.frame.window_ms"),
    ("window_ms 1e9", "window_ms: 1.0e+9  #<-", "model.frame.window_ms"),
    ("window_ms text", "window_ms: long  #<-", "model.frame.window_ms"),
    ("samples 0", "samples: 0  #<-", "model.frame.samples"),
    ("samples negative", "samples: -100  #<-", "model.frame.samples"),
    ("samples fractional", "samples: 1500.5  #<-", "model.frame.samples"),
    ("samples 1e9", "samples: 1.0e+9  #<-", "model.frame.samples"),
    ("samples 200000 (81 points: GBs)", "samples: 200000  #<-", "model.frame.samples"),
    ("samples a 400-digit number", "samples: " + "9" * 400 + "  #<-", "model.frame.samples"),
    ("samples too coarse for the contact", "samples: 100  #<-", "model.frame.samples"),
    ("rtol 0", "rtol: 0  #<-", "model.frame.rtol"),
    ("rtol above 1e-2", "rtol: 0.1  #<-", "model.frame.rtol"),
    ("rtol below 1e-14", "rtol: 1.0e-15  #<-", "model.frame.rtol"),
    ("atol above 1e-3", "atol: 0.01  #<-", "model.frame.atol"),
    ("atol below 1e-16", "atol: 1.0e-17  #<-", "model.frame.atol"),
    ("hand_stiffness below 100 N/m", "hand_stiffness: 50  #<-", "model.frame.hand_stiffness"),
    ("hand_stiffness above 1e6 N/m", "hand_stiffness: 2.0e+6  #<-", "model.frame.hand_stiffness"),
    ("hand_stiffness text", "hand_stiffness: firm  #<-", "model.frame.hand_stiffness"),
    ("hand_damping negative", "hand_damping: -1  #<-", "model.frame.hand_damping"),
    ("hand_damping above 1e4 N s/m", "hand_damping: 2.0e+4  #<-", "model.frame.hand_damping"),
]


@pytest.mark.parametrize("case, body, key", BAD, ids=[c[0] for c in BAD])
def test_a_bad_frame_value_is_one_line_naming_its_key(case, body, key):
    text = edit("  kind: frame\n", "  kind: frame\n  frame: 3  #<-\n") if body is None else framed(body)
    exc = refused(text)
    assert exc.key == key, str(exc)
    assert exc.line == marked_line(text), str(exc)


@pytest.mark.parametrize("kind", ["  kind: lumped\n", "  formulation: paper\n"],
                         ids=["kind lumped", "kind not given, a lumped key"])
def test_a_frame_section_without_the_frame_kind_is_refused(kind):
    text = framed("hand: free  #<-", kind)
    exc = refused(text)
    assert exc.key == "model.frame" and "model.kind: frame" in exc.message


@pytest.mark.parametrize("v0", ["0.5", "81", "1.0e+308"])
def test_the_frame_takes_ball_speeds_of_a_tennis_court(v0):
    text = edit("  params: {v0: 25.0}\n", f"  params: {{v0: {v0}}}  #<-\n")
    exc = refused(text)
    assert exc.key == "model.params.v0" and exc.line == marked_line(text) and "m/s" in exc.message
    # the lumped model takes any positive speed
    assert loads(edit("  kind: frame\n", "  kind: lumped\n", text), source=SOURCE).params.v0 == float(v0)


# the edges of every range are taken (the ranges are not tighter than written)
GOOD = ["elements: 8\nbending_modes: 8", "elements: 200\nbending_modes: 30\nsamples: 5000", "damping_ratio: 0",
        "damping_ratio: 0.5", "stiffness_factors: {handle: 0.1, throat: 10, head: 10}", "window_ms: 20\nsamples: 80",
        "window_ms: 500\nsamples: 2000", "rtol: 1.0e-14\natol: 1.0e-16", "rtol: 1.0e-2\natol: 1.0e-3",
        "hand_stiffness: 100\nhand_damping: 0", "hand_stiffness: 1.0e+6\nhand_damping: 1.0e+4"]


@pytest.mark.parametrize("body", GOOD)
def test_the_edges_of_the_ranges_are_taken(body):
    assert loads(framed(body), source=SOURCE).kind == "frame"
    assert loads(edit("  params: {v0: 25.0}\n", "  params: {v0: 80}\n", framed(body)), source=SOURCE).params.v0 == 80


def test_samples_are_bounded_by_the_states_a_sweep_holds(frame_pure_drive):
    # the states of one impact: two per modal coordinate (the two rigid motions and the bending modes),
    # two for the bed's mass and two for the ball
    modes = frame_pure_drive.setup.bending_modes
    states = 2 * (modes + 2) + 2 + 2
    assert frame_pure_drive.dynamics.n_states == states == 2 * (modes + 4)
    # (bending_modes + 4) x samples <= 200 000: 81 points x 400 000 states x 8 B = 260 MB of states, about 1 GB with
    # the copies and the exact solution's complex intermediates (measured: 1.1 GB for 20 000 samples, 6 modes)
    for modes, most in ((6, 20_000), (30, 5_882), (1, 40_000)):
        body = f"elements: 34\nbending_modes: {modes}\nsamples: {most}"
        assert loads(framed(body), source=SOURCE).frame.samples == most
        exc = refused(framed(body.replace(f"samples: {most}", f"samples: {most + 1}")))
        assert exc.key == "model.frame.samples" and f"{most:,}" in exc.message


def test_samples_resolve_the_shortest_contact():
    # a sample every 0.25 ms at most: 2 000 over 500 ms; the default 1 500 samples over 500 ms are too few
    exc = refused(framed("window_ms: 500"))
    assert exc.key == "model.frame.samples" and "2,000" in exc.message
    assert loads(framed("window_ms: 500\nsamples: 2000"), source=SOURCE).frame.window == pytest.approx(0.5)


# --------------------------------------------------------------- which model a config without a kind gets

@pytest.mark.parametrize("data, mark", [
    ({"model": {"formulation": "paper"}}, "model.formulation"),
    ({"model": {"contact": "linear"}}, "model.contact"),
    ({"model": {"contact_smoothing": 1e-4}}, "model.contact_smoothing"),
    ({"model": {"ball_restitution": 0.83}}, "model.ball_restitution"),
    ({"model": {"params": {"v0": 25.0, "c": 2.0}}}, "model.params.c"),
    ({"simulation": {"duration": 0.01, "samples": 1001}}, "simulation.duration"),
    ({"simulation": {"from_tip_cm": 17.0, "p": 0.05}}, "simulation.p"),
    ({"sweep": {"points": 11, "p_min": -0.1}}, "sweep.p_min"),
    ({"sweep": {"level": 0.5}}, "sweep.level"),
    ({"design": {"variables": {"k2": [1e5, 3e5]}}}, "design.variables.k2"),
    ({"design": {"variables": {"I": [0.01, 0.02]}}}, "design.variables.I"),
    ({"design": {"objective": {"name": "min_peak"}}}, "design.objective.name"),
    ({"design": {"objective": {"name": "wide_sweet_spot"}}}, "design.objective.name"),
    ({"design": {"objective": {"name": "place_sweet_spot"}}}, "design.objective.name"),
    ({"design": {"objective": {"name": "robust"}}}, "design.objective.name"),
])
def test_each_key_only_the_lumped_model_reads_is_a_lumped_mark(data, mark):
    assert lumped_mark(data) == mark


@pytest.mark.parametrize("data", [
    {}, {"model": None}, {"model": {"params": {"v0": 25.0}}}, {"model": {"frame": {"hand": "free"}}},
    {"design": {"objective": {"name": "worst_vibration"},
                "variables": {"lead_g": {"12_oclock": [0, 3]}, "string_tension_lb": [45, 60], "mass_tilt": [-1, 1]}}},
    {"model": "text", "design": ["not", "a", "section"]}, {"simulation": {}, "sweep": None},
    {"simulation": {"from_tip_cm": 17.0}, "sweep": {"points": 41}},
])
def test_the_frame_models_keys_and_bad_sections_are_no_lumped_mark(data):
    # the frame's own design problem, v0, the impact point in cm and the sweep's points (both models read
    # them), and sections that are not mappings
    # (refused later by the parser, naming their key) leave a spec-sheet config on the frame
    assert lumped_mark(data) is None


def test_a_frame_design_problem_on_a_spec_sheet_gets_the_frame():
    design = ("design:\n  objective: {name: worst_vibration, zone_from_tip_cm: [12, 22]}\n"
              "  variables: {string_tension_lb: [45, 60]}\n")
    cfg = loads(edit("  kind: frame\n", "") + design, source=SOURCE)
    assert cfg.kind == "frame" and cfg.frame_design is not None and cfg.design is None


def test_a_spec_sheet_with_a_point_in_cm_and_a_sweep_s_points_gets_the_frame():
    # both models read simulation.from_tip_cm and sweep.points: they leave a bare sheet on the frame
    cfg = loads(edit("  kind: frame\n", "") + "simulation: {from_tip_cm: 17}\nsweep: {points: 41}\n", source=SOURCE)
    assert cfg.kind == "frame"
