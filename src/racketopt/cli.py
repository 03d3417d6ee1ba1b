"""The ``racketopt`` command line.

Exit codes: 0 success, 2 bad input (config or arguments), 3 the solver did not succeed,
1 anything unexpected.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

EXIT_OK, EXIT_UNEXPECTED, EXIT_BAD_INPUT, EXIT_SOLVER = 0, 1, 2, 3


class BadInput(Exception):
    """Bad command-line input: reported as one line, exit code 2."""


def _out_dir(args, cfg, sub: str | None = None) -> Path:
    if getattr(args, "out", None):
        return Path(args.out)
    base = Path("results") / cfg.name
    return base / sub if sub else base


def _impact_point(cfg, args) -> float:
    from .params import ParameterError

    if getattr(args, "p", None) is None:
        return cfg.p
    try:
        return cfg.params.check_impact_point(args.p, "--p")
    except ParameterError as exc:
        raise BadInput(f"{cfg.source}: {exc}") from None


def cmd_validate(args) -> int:
    from .config import load

    cfg = load(args.config)
    parts = [f"{cfg.source}: ok", f"{cfg.spec.formulation} formulation", f"{cfg.spec.contact} contact"]
    if cfg.design is not None:
        d = cfg.design
        parts.append(f"design problem {d.objective.name} over {', '.join(v.name for v in d.variables)}")
    print("; ".join(parts))
    return EXIT_OK


def cmd_simulate(args) -> int:
    from . import plots
    from .config import load
    from .metrics import SUMMARY_UNITS, impact_summary
    from .model import STATE_NAMES
    from .output import provenance, save_figure, write_columns, write_json
    from .simulate import simulate

    cfg = load(args.config)
    p = _impact_point(cfg, args)
    imp = simulate(cfg.params, p, cfg.spec, cfg.settings)
    summary = {**impact_summary(imp), "units": SUMMARY_UNITS,
               "provenance": provenance(cfg, design=cfg.params.as_dict())}
    contact = summary["contact"]
    out = _out_dir(args, cfg, "simulate")
    table = {"t": imp.t, **{n: imp.states[:, i] for i, n in enumerate(STATE_NAMES)},
             "alpha": imp.alpha, "contact_force": imp.contact_force, "hand_force": imp.hand_force,
             "delta1": imp.delta1, "energy": imp.energy}
    write_columns(out / "timeseries.csv", table)
    save_figure(plots.impact_figure(imp), out / "impact.png")
    write_json(out / "summary.json", summary)
    print(f"impact at p = {p:+.4f} m ({cfg.spec.formulation}, {cfg.spec.contact} contact)")
    print(f"  first peak-to-peak of alpha over {cfg.settings.window * 1e3:g} ms: "
          f"{summary['peak_to_peak']:,.1f} rad/s^2")
    print(f"  spectrum peaks: {', '.join(f'{f:.0f}' for f in summary['spectrum_peaks_hz'])} Hz "
          f"(highest {summary['spectrum_highest_peak_hz']:.0f} Hz)")
    print(f"  peak hand force: {summary['hand_force_peak']:.2f} N")
    if contact is not None:
        print(f"  contact time {contact['contact_time'] * 1e3:.3f} ms, rebound speed "
              f"{contact['rebound_speed']:.2f} m/s, e_A = {contact['e_apparent']:.3f}")
    print(f"wrote {out}/timeseries.csv, summary.json, impact.png")
    return EXIT_OK


def cmd_sweep(args) -> int:
    from . import plots
    from .config import load
    from .output import provenance, save_figure, write_columns, write_json
    from .sweetspot import curve_for_config

    cfg = load(args.config)
    curve = curve_for_config(cfg)
    out = _out_dir(args, cfg, "sweep")
    write_columns(out / "sweep.csv", plots.curve_arrays(curve))
    save_figure(plots.sweet_spot_figure([(cfg.name, curve)], f"Sweet-spot curve: {cfg.name}"),
                out / "sweep.png")
    write_json(out / "summary.json", {**curve.as_dict(),
                                      "units": {"sweet_spot": "m", "min_peak_to_peak": "rad/s^2",
                                                "width": "m", "level": "rad/s^2"},
                                      "provenance": provenance(cfg, design=cfg.params.as_dict())})
    lo, hi = curve.interval
    note = " (reaches the end of the range)" if any(curve.clipped) else ""
    print(f"sweet spot: p = {curve.sweet_spot:+.4f} m, first peak-to-peak {curve.min_peak_to_peak:,.1f} rad/s^2")
    print(f"width at {curve.level:,.0f} rad/s^2: {curve.width:.4f} m, from {lo:+.4f} to {hi:+.4f} m{note}")
    print(f"wrote {out}/sweep.csv, summary.json, sweep.png")
    return EXIT_OK


def cmd_modes(args) -> int:
    from .config import load
    from .modes import modes

    cfg = load(args.config)
    p = _impact_point(cfg, args)
    m = modes(cfg.params, p, cfg.spec)
    print(f"modes at p = {p:+.4f} m ({cfg.spec.formulation} formulation, ball in contact)")
    print(m.table())
    return EXIT_OK


def cmd_reproduce(args) -> int:
    from .reproduce import reproduce

    out = Path(args.out) if args.out else Path("results") / "reproduce"
    ok = reproduce(out)
    return EXIT_OK if ok else EXIT_UNEXPECTED


def cmd_solve(args) -> int:
    from .config import load
    from .optimize import solve_and_write

    cfg = load(args.config)
    if cfg.design is None:
        raise BadInput(f"{cfg.source}: design: a solve needs a design section (variables, objective)")
    out = _out_dir(args, cfg)
    result = solve_and_write(cfg, out)
    if args.report:
        from .report import write_report

        write_report(cfg, out, result=result)
        print(f"wrote {out}/report.html, report.md, sensitivity.csv")
    return EXIT_OK if result.status == "optimal" else EXIT_SOLVER


class _Parser(argparse.ArgumentParser):
    """argparse with bad arguments reported as one line (exit code 2)."""

    def error(self, message):
        self.exit(EXIT_BAD_INPUT, f"racketopt: error: {message} (see racketopt --help)\n")


def cmd_batch(args) -> int:
    from .batch import batch_command

    return batch_command(args)


def cmd_fit(args) -> int:
    from .calibrate import fit_command

    return fit_command(args)


def cmd_report(args) -> int:
    from .report import report_command

    return report_command(args)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of all subcommands."""
    from . import __version__

    parser = _Parser(
        prog="racketopt", description="Tennis-racket design by optimisation of the racket-ball impact model.")
    parser.add_argument("--version", action="version", version=f"racketopt {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=_Parser)

    p = sub.add_parser("simulate", help="one impact: time series and summary")
    p.add_argument("config")
    p.add_argument("--p", type=float, help="impact point [m] (default: simulation.p)")
    p.add_argument("--out", help="output folder (default results/<name>/simulate)")
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser("sweep", help="sweet-spot curve, sweet spot and width")
    p.add_argument("config")
    p.add_argument("--out", help="output folder (default results/<name>/sweep)")
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("modes", help="natural frequencies, damping and nodes")
    p.add_argument("config")
    p.add_argument("--p", type=float, help="impact point [m] (default: simulation.p)")
    p.set_defaults(func=cmd_modes)

    p = sub.add_parser("solve", help="solve the config's design problem")
    p.add_argument("config")
    p.add_argument("--out", help="output folder (default results/<name>)")
    p.add_argument("--report", action="store_true", help="also write the sensitivity report")
    p.set_defaults(func=cmd_solve)

    p = sub.add_parser("report", help="sensitivity report of a solved design (DIR) or any design (CONFIG)")
    p.add_argument("target", help="a solve's output folder, or a config file")
    p.add_argument("--out", help="output folder (default: DIR itself, or results/<name>/report)")
    p.set_defaults(func=cmd_report)

    p = sub.add_parser("batch", help="a scripted study of many runs")
    p.add_argument("study", help="study file (YAML)")
    p.add_argument("--workers", type=int, help="worker processes (default: the number of cores)")
    p.add_argument("--resume", action="store_true", help="skip the cases already finished")
    p.add_argument("--scheduler", help="address of a Dask scheduler (needs the dask extra)")
    p.add_argument("--out", help="output folder (default results/<study name>)")
    p.set_defaults(func=cmd_batch)

    p = sub.add_parser("fit", help="calibrate model parameters to measurements")
    p.add_argument("measurements", help="measurement file (YAML)")
    p.add_argument("--out", help="output folder (default results/<name>/fit)")
    p.set_defaults(func=cmd_fit)

    p = sub.add_parser("reproduce", help="the paper's Figures 5-7 and its claims, checked")
    p.add_argument("--out", help="output folder (default results/reproduce)")
    p.set_defaults(func=cmd_reproduce)

    p = sub.add_parser("validate", help="check a config without running it")
    p.add_argument("config")
    p.set_defaults(func=cmd_validate)
    return parser


def main(argv=None) -> int:
    """Entry point of the ``racketopt`` console script."""
    from .config import ConfigError
    from .params import ParameterError

    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ConfigError, BadInput) as exc:
        print(f"racketopt: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except ParameterError as exc:
        print(f"racketopt: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("racketopt: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # anything unexpected: one line, the traceback on request
        if os.environ.get("RACKETOPT_DEBUG"):
            raise
        print(f"racketopt: unexpected error: {type(exc).__name__}: {exc} "
              f"(set RACKETOPT_DEBUG=1 for the traceback)", file=sys.stderr)
        return EXIT_UNEXPECTED


if __name__ == "__main__":
    sys.exit(main())
