"""Numbers people can read (issue 22, items 8, 10, 11 and 14): caveats beside the numbers they concern, one
vocabulary for the frequencies, solve's spec sheet before and after, and the smaller ones. The numbers are
checked against the docs' formulas and the configs' own spec sheets, not against the code's output."""

from __future__ import annotations

import json
import re
from pathlib import Path
from types import SimpleNamespace

import pytest

from racketopt.cli import main
from racketopt.config import load, loads

ROOT = Path(__file__).resolve().parents[2]
PD_FREQUENCY = 2.69 * 71 - 27.7  # Hz: the RA 71 sheet's free frame frequency by docs/racket.md, section 5
KG_PER_LB = 0.45359237
BED_END = 1.0 + 2 * 16.3  # cm from the tip: the 100 in^2 face, centre 17.3 cm (docs/racket.md, section 1)


@pytest.fixture(scope="module")
def paper_pd(tmp_path_factory, pure_drive_yaml):
    path = tmp_path_factory.mktemp("pd") / "pd.yaml"
    path.write_text(pure_drive_yaml("paper") + "sweep: {points: 41}\n")
    return path


def test_spec_carries_the_caveats_in_the_table_and_beside_each_value(paper_pd, capsys):
    assert main(["spec", str(paper_pd), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    power = data["sweet_spots"]["power"]
    assert "not physical with the paper formulation" in power["caveat"]
    # the paper power spot sits at a rod end, 20 cm + p from the tip (docs/racket.md section 1): off the strings
    assert abs(power["from_tip_cm"] - (20 + 100 * power["p_m"])) < 1e-6
    assert (power["from_tip_cm"] > BED_END or power["from_tip_cm"] < 1.0) and "off the strings" in power["caveat"]
    assert "not validated on a real frame" in data["sweet_spots"]["vibration"]["caveat"]
    assert main(["spec", str(paper_pd)]) == 0
    text = capsys.readouterr().out
    row = next(line for line in text.splitlines() if line.strip().startswith("power sweet spot"))
    assert "off the strings; not physical (paper)" in row
    assert "note: power sweet spot: not physical with the paper formulation" in text


def test_one_vocabulary_for_the_frequencies_in_spec_and_modes(paper_pd, capsys):
    assert main(["spec", str(paper_pd)]) == 0
    text = capsys.readouterr().out
    assert f"{PD_FREQUENCY:.1f} Hz free frame" in text and "Hz hand-held frame" in text
    assert "held by the hand" not in text and "free (c = 0)" not in text
    assert f"string tension           55.0 lb ({55 * KG_PER_LB:.1f} kg)" in text
    assert re.search(r"RA\s+71 ", text)  # the sheet's own RA back from its frequency
    assert main(["modes", str(paper_pd)]) == 0
    text = capsys.readouterr().out
    assert "with the ball on the strings" in text.splitlines()[0] and "ball in contact" not in text
    assert f"free frame (ball gone): mode 1 {PD_FREQUENCY:.1f} Hz" in text
    assert "hand-held frame (ball gone): mode 1 " in text


def test_the_frame_model_uses_the_same_words_for_its_frequencies(capsys):
    """On the frame model, modes said "free, and in the model's hand" (the explorer: tests/app): the words are
    FREQUENCY_NAMES' there too."""
    from racketopt.units import FREQUENCY_NAMES

    assert main(["modes", str(ROOT / "configs" / "rackets" / "babolat_pure_drive_2021.yaml")]) == 0
    head, columns = capsys.readouterr().out.splitlines()[:2]
    for which in ("free", "hand"):
        assert FREQUENCY_NAMES[which] in head and f"{FREQUENCY_NAMES[which]} [Hz]" in columns
    assert "model's hand" not in head


def test_simulate_says_e_a_is_not_physical_on_paper(paper_pd, tmp_path, capsys):
    assert main(["simulate", str(paper_pd), "--out", str(tmp_path)]) == 0
    assert "rebound speed and e_A: not physical" in capsys.readouterr().out
    contact = json.loads((tmp_path / "summary.json").read_text())["contact"]
    assert "not physical" in contact["caveat"] and contact["e_apparent"] > 0


def test_solve_on_a_racket_prints_the_spec_sheet_before_and_after(tmp_path):
    from racketopt.optimize import solve_and_write

    cfg = load(ROOT / "configs" / "customise" / "pure_drive_lead.yaml").with_changes(
        {"design.solver.starts": 1, "design.solver.max_iter": 15, "design.objective.points": 3,
         "design.solver.samples": 101, "sweep.points": 21, "design.solver.screen": 0})
    lines = []
    result = solve_and_write(cfg, tmp_path, log=lines.append)
    text = "\n".join(lines)
    table = text[text.index("  spec sheet "):]
    row = {line[:46].strip(): line[46:].split() for line in table.splitlines()[1:]
           if not line.strip().startswith("note")}
    lead = sum(v for k, v in result.values.items() if k.startswith("lead_g."))
    tension = result.values["string_tension_lb"]
    assert float(row["mass [g]"][0]) == pytest.approx(318.0)
    assert float(row["mass [g]"][1]) == pytest.approx(318 + lead, abs=0.06)
    assert float(row["string tension [lb]"][0]) == 55.0
    assert float(row["string tension [lb]"][1]) == pytest.approx(tension, abs=0.06)
    assert float(row["string tension [kg]"][1]) == pytest.approx(tension * KG_PER_LB, abs=0.06)
    assert float(row["frame frequency, mode 1, free frame [Hz]"][0]) == pytest.approx(PD_FREQUENCY, abs=0.06)
    for key in ("balance [cm from the butt]", "balance [pts head-light]", "swingweight [kg cm^2]",
                "vibration sweet spot [cm from the tip]", "shock sweet spot [cm from the tip]",
                "power sweet spot [cm from the tip]"):
        assert key in row
    assert "not physical (paper)" in " ".join(row["power sweet spot [cm from the tip]"])


def test_the_recipe_shows_all_three_sweet_spots_with_their_caveats():
    from racketopt.config.caveats import PAPER_POWER
    from racketopt.optimize.recipe_text import spots_table

    def sheet(power_cm):
        spot = {"p_m": 0.0, "from_butt_cm": 0.0, "caveat": None}
        return {"sweet_spots": {"vibration": {**spot, "from_tip_cm": 27.0}, "shock": {**spot, "from_tip_cm": 29.0},
                                "power": {**spot, "from_tip_cm": power_cm, "caveat": PAPER_POWER}}}

    rows = spots_table([("before", sheet(40.0)), ("after", sheet(39.0))], 0, "paper")
    assert len(rows) == 2 + 3  # header, rule and three spots (the power row was left out on paper)
    assert "not physical (paper)" in rows[-1] and "| -1.0 |" in rows[-1]


def test_the_tornado_charts_leave_out_v0_as_the_text_does():
    from racketopt.config.params import PARAM_NAMES
    from racketopt.plots.report import figure_tornado
    from racketopt.report.sensitivity_report import TORNADO_PARAMETERS
    from racketopt.report.wording import NOT_RANKED

    assert "v0" in NOT_RANKED and set(TORNADO_PARAMETERS) == set(PARAM_NAMES) - {"v0"}
    effect = SimpleNamespace(per_percent={n: 0.1 for n in PARAM_NAMES}, elasticity={n: 0.2 for n in PARAM_NAMES},
                             value=1.0)
    local = SimpleNamespace(items=[SimpleNamespace(quantity=q) for q in ("sweet_spot", "min_peak_to_peak",
                                                                          "worst_peak_to_peak")],
                            get=lambda q: effect)
    fig = figure_tornado("baseline", local, TORNADO_PARAMETERS)
    assert all("v0" not in [t.get_text() for t in ax.get_yticklabels()] for ax in fig.axes)


def test_a_study_over_the_impact_point_of_a_racket_plots_cm_from_the_tip(tmp_path, pure_drive_yaml):
    from racketopt.batch import load_study, run_study
    from racketopt.batch.outputs import summary_data

    (tmp_path / "pd.yaml").write_text(pure_drive_yaml("paper"))
    (tmp_path / "study.yaml").write_text("name: face\nbase: pd.yaml\nrun: simulate\n"
                                         "design:\n  grid:\n    simulation.p: {from: -0.1, to: 0.1, points: 3}\n")
    result = run_study(load_study(tmp_path / "study.yaml"), tmp_path / "out", workers=0)
    s = summary_data(result)
    (x,) = s.factors
    assert s.factor_units[x] == "cm"
    assert list(s.table.column(x)) == pytest.approx([20 + 100 * p for p in (-0.1, 0.0, 0.1)])  # 20 cm + p
    assert "not physical" in s.caveats["e_apparent"]


def test_a_front_traded_against_paper_power_says_so(tmp_path):
    from racketopt.fronts import Front, FrontPoint
    from racketopt.report.fronts import _labels, write_front

    cfg = load(ROOT / "configs" / "pareto_vibration_power.yaml")
    pts = [FrontPoint(b, "optimal", {"k2": 2e5}, None, 2e4 + 1e3 * i, b, -1e3, 1) for i, b in enumerate((20, 21))]
    front = Front(cfg, "rebound_speed_min", "rebound_speed", "max", pts, 2.1e4, 19.5, "rad/s^2", "m/s", 1.0)
    write_front(front, tmp_path, log=lambda _m: None)
    data = json.loads((tmp_path / "front.json").read_text())
    assert "not physical" in data["caveats"]["rebound_speed"] and data["caveats"]["objective"] is None
    labels = _labels(front)
    assert "not physical (paper)" in labels["quantity"] and any("not physical" in c for c in labels["caveats"])
    assert "wide sweet spot" not in labels["objective"] and "worst first peak-to-peak of α" in labels["objective"]
    assert "+0.000 to +0.150 m" in labels["objective"]  # the config's zone, [0.0, 0.15] m


def test_the_explorer_shows_bench_precision_and_the_caveats(pure_drive_yaml):
    pytest.importorskip("bokeh")
    from racketopt.app.page import _numbers_html
    from racketopt.app.session import ExplorerSession
    from racketopt.units import bench_value

    assert bench_value(27.453, "cm from the tip") == "27.5" and bench_value(9641.8, "rad/s²") == "9,642"
    session = ExplorerSession(loads(pure_drive_yaml("paper") + "sweep: {points: 41}\n", "pd.yaml"))
    labels = [row[0] for row in session.number_rows()]
    assert "e_A at the chosen point" not in labels  # not physical on paper: not shown
    assert {"mode 1, free frame", "mode 1, hand-held frame", "mode 1, with the ball on the strings"} <= set(labels)
    page = _numbers_html(session.number_rows(), session.number_caveats())
    assert "not validated on a frame" in page and "12-14 cm" in page
    cells = re.findall(r"<td[^>]*>(?:<b>)?([0-9,.+-]+)(?:</b>)?</td><td[^>]*>[^<]*</td><td[^>]*>cm from the tip", page)
    assert cells and all(re.fullmatch(r"\d+\.\d", c) for c in cells)
    assert f"{PD_FREQUENCY:.1f}" in page
