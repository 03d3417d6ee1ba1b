"""Tests of the sensitivity report as written (racketopt.report.sensitivity_report).

The report is built for every shipped config: the design configs from a real solve output
folder (``solve_and_write`` into a temporary folder, one start to keep it short), the others
from the config itself. Its numbers are checked against ``racketopt.analysis.sensitivity``
computed here again. Solves and reports are shared by the session fixtures of conftest.py.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from racketopt import cli
from racketopt.cli.commands import cmd_report
from racketopt.report import wording, write_report
from racketopt.config import from_dict, load
from racketopt.config import PARAM_NAMES, Params
from racketopt.analysis.sensitivity import ROW_COLUMNS, local_sensitivities
from racketopt.analysis import curve_for_config, impact_distribution_stats

ROOT = Path(__file__).resolve().parents[2]
# the report takes the lumped model's configs; a frame config is refused (docs/frame.md, section 7)
CONFIGS = sorted(c for c in (ROOT / "configs").glob("*.yaml") if load(c).kind == "lumped")
DESIGN_CONFIGS = [c.stem for c in CONFIGS if load(c).design is not None]
PLAIN_CONFIGS = [c.stem for c in CONFIGS if load(c).design is None]
DATA_URI = "data:image/png;base64,"


def run(args, cwd: Path, timeout: float = 300) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "RACKETOPT_DEBUG"}
    return subprocess.run([sys.executable, "-m", "racketopt", *map(str, args)], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=timeout)


# ------------------------------------------------------------------ helpers

def report_folder(name: str, solved, paper_report, tmp_path_factory) -> Path:
    if name in DESIGN_CONFIGS:
        return solved(name)
    if name == "paper_baseline":
        return paper_report
    out = tmp_path_factory.mktemp(name)
    write_report(load(ROOT / "configs" / f"{name}.yaml"), out)
    return out



def md_figures(md: str) -> list[str]:
    return re.findall(r"!\[[^\]]*\]\(([^)]+)\)", md)


def read_csv(path: Path):
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    return rows[0], rows[1:]


def md_table_after(md: str, heading: str) -> list[list[str]]:
    """Body rows of the first table after the line starting with ``heading``."""
    lines = md.splitlines()
    i = next(i for i, line in enumerate(lines) if line.startswith(heading))
    while not lines[i].startswith("|"):
        i += 1
    rows = []
    i += 2  # header and separator
    while i < len(lines) and lines[i].startswith("|"):
        rows.append([c.strip() for c in lines[i].strip("|").split(" | ")])
        i += 1
    return rows


def number(cell: str):
    return None if cell == "-" else float(cell.replace(",", ""))


def check_folder(out: Path, designs: set[str]):
    """The three report files, every figure embedded once, no external reference."""
    page = (out / "report.html").read_text(encoding="utf-8")
    md = (out / "report.md").read_text(encoding="utf-8")
    figures = md_figures(md)
    assert len(figures) >= 5 + len(designs) - 1  # sweet spot, alpha, spectra, modes, one tornado per design
    assert len(set(figures)) == len(figures)
    for name in figures:
        assert (out / name).is_file() and (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in out.glob("report_*.png")) == sorted(figures)
    assert page.count(DATA_URI) == len(figures)
    # the embedded images are the files written beside report.md
    embedded = re.findall(r'src="data:image/png;base64,([^"]+)"', page)
    import base64

    assert sorted(base64.b64decode(e) for e in embedded) == sorted((out / n).read_bytes() for n in figures)
    low = page.lower()
    for bad in ("http://", "https://", "<script", "<link", "@import", "url(", "<iframe", "//cdn"):
        assert bad not in low, bad
    srcs = re.findall(r'(?:src|href)\s*=\s*"([^"]*)"', page)
    assert srcs and all(s.startswith(DATA_URI) for s in srcs)
    assert page.startswith("<!DOCTYPE html>") and page.rstrip().endswith("</html>")
    header, rows = read_csv(out / "sensitivity.csv")
    assert header == ["design", *ROW_COLUMNS]
    assert {r[0] for r in rows} == designs
    for d in designs:
        assert {r[4] for r in rows if r[0] == d} == set(PARAM_NAMES)
    assert not list(out.glob(".*.tmp"))  # no temporary file left behind
    return page, md


# ------------------------------------------------------------------ every shipped config

@pytest.mark.parametrize("name", [c.stem for c in CONFIGS])
def test_report_builds_for_every_shipped_config(name, solved, paper_report, tmp_path_factory):
    out = report_folder(name, solved, paper_report, tmp_path_factory)
    designs = {"baseline", "optimum"} if name in DESIGN_CONFIGS else {"baseline"}
    page, md = check_folder(out, designs)
    assert "Summary" in md and "What the numbers mean for the racket" in md and "Robust view" in md
    if name in DESIGN_CONFIGS:
        stored = json.loads((out / "result.json").read_text())
        assert "Post-optimal sensitivities" in md
        # the summary's sweet spots are those of the solve (re-verified from result.json)
        rows = {r[0]: r for r in md_table_after(md, "## Summary")}
        spot = rows["sweet spot p [m]"]
        assert float(spot[1]) == pytest.approx(stored["sweet_spot"]["baseline"], abs=6e-5)
        assert float(spot[2]) == pytest.approx(stored["sweet_spot"]["optimum"], abs=6e-5)
        objective = next(r for k, r in rows.items() if k.startswith("objective"))
        assert number(objective[2]) == pytest.approx(stored["objective"]["optimum"], rel=1e-3, abs=1e-4)
    else:
        assert "Post-optimal" not in md


def test_report_of_an_unsolved_design_config(tmp_path):
    cfg = load(ROOT / "configs" / "move_sweetspot.yaml")
    out = tmp_path / "rep"
    assert write_report(cfg, out) == out / "report.html"
    _page, md = check_folder(out, {"baseline"})
    assert "has not been solved" in md and "Post-optimal" not in md


# ------------------------------------------------------------------ numbers agree with racketopt.sensitivity

def check_numbers(md: str, csv_rows, label: str, ls):
    # sensitivity.csv: the rows of LocalSensitivities.rows(), 10 significant digits
    mine = [r for r in csv_rows if r[0] == label]
    expected = list(ls.rows())
    assert len(mine) == len(expected)
    for got, want in zip(mine, expected):
        assert got[1] == want[0] and got[2] == want[1] and got[4] == want[3] and got[5] == want[4]
        for g, w in zip(got[6:], want[5:]):
            if w is None:
                assert g == ""
            else:
                assert float(g) == pytest.approx(w, rel=1e-9, abs=1e-300)
    # the tables of report.md, 4 significant digits
    for s in ls.items:
        rows = md_table_after(md, f"#### {label} / {s.quantity}:")
        assert [r[0] for r in rows] == list(PARAM_NAMES)
        for r in rows:
            n = r[0]
            for cell, want in zip(r[2:5], (s.derivative[n], s.per_percent[n], s.elasticity[n])):
                got = number(cell)
                assert (got is None) == (want is None)
                if want is not None:
                    assert got == pytest.approx(want, rel=6e-4, abs=1e-300), (s.quantity, n)
    # the ranking and the sentences: the 3 strongest racket parameters of the sweet spot
    spot = ls.get("sweet_spot")
    top = sorted((n for n in PARAM_NAMES if n != "v0"), key=lambda n: -abs(spot.per_percent[n]))[:3]
    section = md.split(f"### {label.capitalize()}: the 3 strongest knobs")[1]
    row = next(r for r in md_table_after(section, "| quantity | value | 1st") if r[0] == "sweet_spot")
    assert [c.split(" ")[0] for c in row[2:5]] == top
    line = next(x for x in section.splitlines() if x.startswith("- The sweet spot (now at"))
    for n in top:
        mm = spot.per_percent[n] * 1e3
        direction = "toward +p (the k3 end)" if mm > 0 else "toward -p (the k2 end)"
        assert f"{abs(mm):.3g} mm {direction} with {wording.MORE[n][0]}" in line
    least = ls.get("min_peak_to_peak")
    n = sorted((n for n in PARAM_NAMES if n != "v0"), key=lambda n: -abs(least.elasticity[n]))[0]
    e = least.elasticity[n]
    assert f"{abs(e):.3g} % {'quieter' if e < 0 else 'rougher'} per 1 % more {wording.NOUN[n]}" in section


def test_baseline_numbers_agree_with_local_sensitivities(paper_report):
    md = (paper_report / "report.md").read_text(encoding="utf-8")
    _h, rows = read_csv(paper_report / "sensitivity.csv")
    cfg = load(ROOT / "configs" / "paper_baseline.yaml")
    check_numbers(md, rows, "baseline", local_sensitivities(cfg))
    # the robust view: the quadrature of the sweet-spot curve the report shows
    stats = impact_distribution_stats(curve_for_config(cfg), cfg.p, cfg.report.impact_std, *cfg.params.rod_range)
    robust = md_table_after(md, "## Robust view")[0]
    assert number(robust[2]) == pytest.approx(stats["expected"], rel=1e-3)
    assert number(robust[3]) == pytest.approx(stats["p90"], rel=1e-3)


def test_optimum_numbers_agree_with_local_sensitivities(solved):
    out = solved("wide_sweetspot")
    stored = json.loads((out / "result.json").read_text())
    cfg = from_dict(stored["provenance"]["config"])
    md = (out / "report.md").read_text(encoding="utf-8")
    _h, rows = read_csv(out / "sensitivity.csv")
    check_numbers(md, rows, "baseline", local_sensitivities(cfg))
    check_numbers(md, rows, "optimum", local_sensitivities(cfg, Params.from_mapping(stored["design"])))


def test_post_optimal_table_of_the_main_job(solved):
    out = solved("wide_sweetspot")
    stored = json.loads((out / "result.json").read_text())
    md = (out / "report.md").read_text(encoding="utf-8")
    rows = {r[0]: r for r in md_table_after(md, "| fixed parameter or bound")}
    # the default list: v0, c and every bound of the constraints (the active ones first)
    assert set(rows) == {"v0", "c", "total_mass", "frequency_mode_1_min", "rebound_speed_min"}
    active = {c["name"] for c in stored["constraints"] if c["active"] and not c["name"].startswith("bounds_")}
    assert {"total_mass", "frequency_mode_1"} <= active
    assert list(rows)[:2] == ["total_mass", "frequency_mode_1_min"]
    assert rows["total_mass"][2].endswith(", active") and rows["rebound_speed_min"][2].endswith("not active")
    envelope = stored["objective_sensitivity"]["per_unit"]
    for name, r in rows.items():
        env, resolve = number(r[3]), number(r[4])
        # the re-solve from the stored optimum gives the multipliers of the same optimum
        assert env == pytest.approx(envelope[name], rel=2e-2, abs=1e-3 * abs(stored["objective"]["optimum"]) / 100)
        if "not active" in r[2]:
            continue
        # envelope theorem and re-solve central difference agree where the optimum is smooth
        assert resolve == pytest.approx(env, rel=0.15), name
    # "one unit more of X changes the optimal objective by Y" sentences
    assert re.search(r"Total racket mass m2 \+ m3 \(total_mass = 0\.36 kg, active\): one kg more changes the "
                     r"optimal objective by [-+]\d", md)


# ------------------------------------------------------------------ command line

def test_solve_with_report_flag(tmp_path):
    parser = cli.build_parser()
    try:
        args = parser.parse_args(["solve", "x.yaml", "--report"])
    except SystemExit:
        pytest.skip("`racketopt solve --report` is not wired in cli.py yet (the other half of issue 4)")
    if not getattr(args, "report", False):
        pytest.skip("`racketopt solve --report` is not wired in cli.py yet (the other half of issue 4)")
    raw = load(ROOT / "configs" / "min_peak.yaml").raw
    raw["design"]["solver"]["starts"] = 1
    import yaml

    cfg_path = tmp_path / "quick.yaml"
    cfg_path.write_text(yaml.safe_dump(raw, sort_keys=False))
    out = tmp_path / "out"
    res = run(["solve", cfg_path, "--report", "--out", out], tmp_path)
    assert res.returncode == 0, res.stderr
    assert (out / "result.json").is_file()
    _page, md = check_folder(out, {"baseline", "optimum"})
    assert "Post-optimal sensitivities" in md
    assert "re-solve" in md


def test_report_command_api(tmp_path):
    """The report command takes argparse-style arguments (target, out)."""
    out = tmp_path / "r"
    rc = cmd_report(argparse.Namespace(target=str(ROOT / "configs" / "paper_baseline.yaml"),
                                                  out=str(out)))
    assert rc == 0 and (out / "report.html").is_file()


def test_report_of_a_failed_solve_says_so(solved, tmp_path, capsys):
    out = tmp_path / "failed"
    out.mkdir()
    stored = json.loads((solved("min_peak") / "result.json").read_text())
    stored["status"], stored["message"] = "failed", "IPOPT did not succeed from any start: test"
    (out / "result.json").write_text(json.dumps(stored))
    assert cli.main(["report", str(out)]) == 0
    capsys.readouterr()
    _page, md = check_folder(out, {"baseline", "optimum"})
    assert "status failed" in md and "post-optimal sensitivities need an optimum" in md


def test_the_constraint_table_tags_a_bound_on_paper_power(solved):
    """Issue 22, item 8: wide_sweetspot's rebound floor is a bound on the paper formulation's power,
    which docs/racket.md section 7 calls not physical; the report's constraint table says so."""
    from racketopt.config.caveats import PAPER_POWER

    md = (solved("wide_sweetspot") / "report.md").read_text(encoding="utf-8")
    rows = {r[0]: r for r in md_table_after(md, "### Constraints")}
    assert rows["rebound_speed"][-1] == "not physical (paper)"
    assert rows["total_mass"][-1] == ""  # a rigid-body number: no caveat
    assert PAPER_POWER in md
