"""The command table of ``racketopt``: each command's arguments, help and handler.

Each handler is a few lines over the public API: it loads the input (which validates it),
calls the computation through the config's model family (:func:`racketopt.families.family_of`:
no handler asks which model a config runs on), and prints what it wrote. Errors are raised, not printed: the entry
point (:func:`racketopt.cli.entry.main`) turns them into one line and an exit code.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Callable


from ..io.files import check_output_folder
from ..io.lock import run_lock
from ..errors import EXIT_OK, EXIT_SOLVER, EXIT_UNEXPECTED, BadInput, ConfigError, Interrupted, error_line
from ..units import fmt
from .match_command import setup_match


@dataclass(frozen=True)
class Command:
    """One subcommand: its name, one-line help, argument setup and handler (returns the exit code)."""

    name: str
    help: str
    setup: Callable
    handler: Callable


def _out_dir(args, name: str, sub: str | None = None, files: tuple[str, ...] = ()) -> Path:
    """The output folder (``--out``, or ``results/<name>[/<sub>]``), checked before any work
    (:func:`racketopt.io.files.check_output_folder`: ``files`` are the names the command writes).
    An empty ``--out`` is an error, not the default folder."""
    if getattr(args, "out", None) is not None:
        return check_output_folder(args.out, files=files)
    base = Path("results") / name
    return check_output_folder(base / sub if sub else base, "output folder", files)


#: The files each command writes into its output folder (checked before the work: none may be a folder);
#: solve's and report's are their model's (:attr:`racketopt.families.Plan.files`).
FILES = {"simulate": ("timeseries.csv", "summary.json", "impact.png"),
         "sweep": ("sweep.csv", "summary.json", "sweep.png", "sweet_spots.png"),
         "pareto": ("front.csv", "front.json", "front.png", "designs.png"),
         "match": ("recipe.md", "match.json", "matched.yaml"),
         "fit": ("fitted.yaml", "fit.json", "fit_report.md", "fit.png"),
         "reproduce": ("claims.json", "claims.md", "fig7_curves.csv")}


def _failed(reason: str) -> int:
    """Exit code 3, its reason on stderr in one line (the files say it too)."""
    import sys

    print(f"racketopt: failed: {error_line(reason)}", file=sys.stderr)
    return EXIT_SOLVER


def _impact_point(family, args) -> float:
    """The impact point of ``--p`` or ``--from-tip-cm`` in the model's coordinate (:meth:`Family.impact_point`)."""
    tip_cm = getattr(args, "from_tip_cm", None)
    if tip_cm is not None and getattr(args, "p", None) is not None:
        raise BadInput(f"{family.cfg.source}: give --p or --from-tip-cm, not both")
    return family.impact_point(getattr(args, "p", None), tip_cm)


def _family(path, args=None):
    """The model family (:func:`racketopt.families.family_of`) of the config of ``path``, with the command
    line's ``--model`` and ``--v0`` applied (checked as config values) and its model's own checks passed
    (:meth:`racketopt.families.Family.check`); the config is its ``cfg``. Every command takes either model
    (docs/frame.md, section 7)."""
    from ..config import load
    from ..families import family_of

    return family_of(_apply_flags(load(path), args))


def _load(path, args=None):
    """The config of :func:`_family` (for the commands that hand configs on: compare, match, explore)."""
    return _family(path, args).cfg


def _apply_flags(cfg, args):
    """``--model`` and ``--v0`` of the command line applied to a loaded config."""
    flags = {"model.kind": getattr(args, "model", None), "model.params.v0": getattr(args, "v0", None)}
    changes = {key: value for key, value in flags.items() if value is not None}
    if not changes:
        return cfg
    try:
        return cfg.with_changes(changes)
    except ConfigError as exc:  # the flag that set the key, else the file's key and the flags that made it wrong
        names = {"model.kind": "--model", "model.params.v0": "--v0"}
        flag = names[exc.key] if exc.key in changes else f"{exc.key} (with {' '.join(map(names.get, changes))})"
        raise BadInput(f"{cfg.source}: {flag}: {exc.message}") from None


# ------------------------------------------------------------------------------ handlers

def cmd_validate(args) -> int:
    """What a run checks before its work, without the work: the config, and a design problem's hits
    placed on its racket (as ``solve`` and ``pareto`` do first)."""
    from ..config.frame_section import kind_reason
    from ..optimize.robust import check_robust

    family = _family(args.config, args)
    cfg = family.cfg
    check_robust(cfg)
    why = kind_reason(cfg.raw, cfg.kind, cfg.racket is not None and cfg.racket.spec is not None)
    parts = [f"{cfg.source}: ok", f"{cfg.kind} model ({why})", *family.describe()]
    if cfg.design is not None:
        d = cfg.design
        parts.append(f"design problem {d.objective.name} over {', '.join(v.name for v in d.variables)}")
    print("; ".join(parts))
    return EXIT_OK


def cmd_simulate(args) -> int:
    family = _family(args.config, args)
    p = _impact_point(family, args)
    out = _out_dir(args, family.cfg.name, "simulate", FILES["simulate"])
    with run_lock(out):
        lines = family.simulate(p, out)
    print("\n".join(lines))
    print(f"wrote {out}/timeseries.csv, summary.json, impact.png")
    return EXIT_OK


def cmd_sweep(args) -> int:
    family = _family(args.config, args)
    out = _out_dir(args, family.cfg.name, "sweep", FILES["sweep"])
    with run_lock(out):
        lines, files = family.sweep(out)
    print("\n".join(lines))
    print(f"wrote {out}/{', '.join(files)}")
    return EXIT_OK


def cmd_modes(args) -> int:
    _family(args.config, args).modes(args.p, args.out, print)
    return EXIT_OK


def cmd_spec(args) -> int:
    import json

    sheet, lines, failure = _family(args.config, args).spec()
    print(json.dumps(sheet, indent=2, allow_nan=False) if args.json else "\n".join(lines))
    if failure:  # as sweep: the sheet is printed, the sweet spots could not be computed
        print(f"racketopt: failed: {failure}", file=sys.stderr)
        return EXIT_SOLVER
    return EXIT_OK


def cmd_compare(args) -> int:
    """Exit codes: 0 every racket compared, 3 some could not be simulated (the files say which),
    2 bad input (nothing written)."""
    from ..analysis.compare import compare_rackets, hit_rules
    from ..config.hits import hits_from_flags, load_hits
    from ..report.compare import FILES as COMPARE_FILES, compare_lines, write_compare

    cfgs = [_load(path, args) for path in args.rackets]  # --model on every racket
    flags = {"mean_cm": args.mean_cm, "sd_cm": args.sd_cm, "uniform_cm": args.uniform_cm,
             "relative_to": args.relative_to, "across_sd_cm": args.across_sd_cm, "speed": args.speed,
             "speed_sd": args.speed_sd}
    given = [f"--{k.replace('_', '-')}" for k, v in flags.items() if v is not None]
    if args.hits and given:
        raise BadInput(f"give either --hits FILE or the hit flags, not both (got --hits and {', '.join(given)})")
    if args.points < 3 or args.points % 2 == 0 or args.points > 2001:
        raise BadInput(f"--points {args.points}: give an odd number from 3 to 2001 (composite Simpson's rule)")
    hits = load_hits(args.hits) if args.hits else hits_from_flags(**flags)
    rules = hit_rules(cfgs, hits, args.points)
    out = _out_dir(args, "compare", hits.name, COMPARE_FILES)
    with run_lock(out):
        given = "the hit flags" if hits.source == "command line" else hits.source
        print(f"comparing {len(cfgs)} racket(s) for the hits of {given}")
        result = compare_rackets(cfgs, hits, args.points, rules=rules, log=lambda m: print(f"  {m}"))
        files = write_compare(result, out)
    print("\n".join(compare_lines(result)))
    print(f"wrote {out}/{', '.join(files)} ({result.wall_time_s:.1f} s)")
    if result.failed:
        return _failed(f"{len(result.failed)} of {len(cfgs)} racket(s) could not be simulated (see {out}/compare.json)")
    return EXIT_OK


def cmd_solve(args) -> int:
    """Exit codes: 0 optimal with a recipe to build, 3 otherwise (the files say why), 2 bad input."""
    family = _family(args.config, args)
    return _run_plan(family.solve_plan(args.report), args, family.cfg.name)


def _run_plan(plan, args, name: str, out=None, heading: str = "") -> int:
    """A checked plan run in its output folder (``out``, else ``--out`` or ``results/<name>``), its
    ``heading`` printed once the folder is locked: exit 0, or 3 and why."""
    out = out if out is not None else _out_dir(args, name, files=plan.files)
    with run_lock(out):
        if heading:
            print(heading)
        failure = plan.run(out, print)
    return _failed(failure) if failure else EXIT_OK


def cmd_pareto(args) -> int:
    from .pareto_command import pareto_and_write

    family = _family(args.config, args)
    cfg = family.cfg
    if cfg.pareto is None:
        raise BadInput(f"{cfg.source}: pareto: the front needs a pareto section (bound, from, to, points; "
                       "levels: a second bound for three objectives) beside the design problem")
    job = family.front_job()  # a frame's bad bounds refused here, before any work
    out = _out_dir(args, cfg.name, "pareto", FILES["pareto"])
    with run_lock(out):
        front = pareto_and_write(cfg, out, job=job)
    good = len(front.verified())
    return EXIT_OK if good >= 2 else _failed(f"{good} of {len(front.points)} points of the front verified optimal "
                                             f"(a front needs 2; see {out}/front.json)")


def cmd_match(args) -> int:
    """``match``: the least lead that gives a racket a reference's numbers (:mod:`.match_command`)."""
    from .match_command import run_match

    return run_match(args, _load, _out_dir, _failed, FILES["match"])


def cmd_report(args) -> int:
    from ..families import family_of
    from ..report import load_target

    target = load_target(args.target)
    family = family_of(target.cfg)
    plan = family.report_plan(target.stored)
    out = check_output_folder(args.out, files=plan.files) if getattr(args, "out", None) is not None else \
        check_output_folder(target.out, "output folder", plan.files)
    what = "the solved design in" if target.stored is not None else "the baseline of"
    return _run_plan(plan, args, target.cfg.name, out=out,
                     heading=f"sensitivity report of {what} {args.target} ({family.model_name})")


def cmd_batch(args) -> int:
    """Exit codes: 0 every case ran (and every solve was optimal); 3 some cases failed or
    some solves did not end optimal (all recorded); 2 bad input (nothing written); 1 the
    executor failed (the finished cases are kept: resume)."""

    from ..batch import RESULTS_CSV, RESULTS_JSONL, STUDY_JSON, SUMMARY_PNG, StudyInterrupted, load_study, run_study

    study = load_study(args.study)
    workers = getattr(args, "workers", None)
    if workers is not None and workers < 0:
        raise ConfigError("--workers", None, "", f"must be 0 (this process) or more (got {workers})")
    scheduler = getattr(args, "scheduler", None)
    if scheduler and workers is not None:
        raise ConfigError("--workers", None, "", "give either --workers or --scheduler (the cluster has its own)")
    out = _out_dir(args, study.name, files=(RESULTS_CSV, RESULTS_JSONL, SUMMARY_PNG, STUDY_JSON))
    try:
        result = run_study(study, out, workers=workers, scheduler=scheduler, resume=bool(args.resume))
    except StudyInterrupted as exc:
        print(f"racketopt: error: {exc}", file=sys.stderr)
        return EXIT_UNEXPECTED
    n, failed, bad = len(result.cases), result.failed, result.not_optimal
    rate = result.ran / result.wall_time_s if result.wall_time_s > 0 else float("nan")
    print(f"{n} of {len(study.cases)} cases finished: {n - len(failed)} ok, {len(failed)} failed"
          + (f", {len(bad)} solves not optimal" if study.run == "solve" else "")
          + f" ({result.ran} run now in {result.wall_time_s:.1f} s, {rate:.2f} cases/s)")
    for c in failed[:5]:
        print(f"  case {c.index + 1} ({', '.join(f'{k} = {fmt(v, 6)}' for k, v in c.inputs.items())}): {c.error}")
    if len(failed) > 5:
        print(f"  ... {len(failed) - 5} more failures in {result.out / RESULTS_CSV}")
    print(f"wrote {result.out}/{RESULTS_CSV}, {RESULTS_JSONL}, {SUMMARY_PNG}, {STUDY_JSON}")
    if failed or bad:
        return _failed(f"{len(failed)} case(s) failed" + (f", {len(bad)} solve(s) not optimal" if bad else "")
                       + f" (see {result.out / RESULTS_CSV})")
    return EXIT_OK


def cmd_fit(args) -> int:
    """Exit codes: 0 converged, 3 not converged (the files are still written). A measurement file with
    ``model.kind: frame`` fits the frame (:func:`racketopt.calibrate.frame_fit.fit_frame`, docs/frame.md)."""
    from ..calibrate import load_measurements

    from ..families import fitting_of

    ms = load_measurements(args.measurements)
    fit, summary_table, write_outputs = fitting_of(ms.kind)  # model.kind: frame: the frame's own fit, the same files
    out = _out_dir(args, ms.name, "fit", FILES["fit"])
    with run_lock(out):
        print(f"fitting {', '.join(fp.name for fp in ms.parameters)} to {ms.n_data} measured values of "
              f"{ms.source} ({ms.settings.starts} starts)")
        try:
            result = fit(ms)
        except Interrupted as exc:  # fit.json and fit_report.md with status interrupted
            exc.message = f"wrote {out}/{', '.join(write_outputs(exc.partial, out))} ({exc.partial.message})"
            raise
        files = write_outputs(result, out)
    print("")
    print(summary_table(result))
    print(f"wrote {out}/{', '.join(files)}")
    return EXIT_OK if result.status == "converged" else _failed(f"fit {result.status} (see {out}/fit.json)")


def cmd_reproduce(args) -> int:
    from ..report.reproduce import reproduce

    out = _out_dir(args, "reproduce", files=FILES["reproduce"])
    with run_lock(out):
        return EXIT_OK if reproduce(out) else EXIT_UNEXPECTED


def cmd_explore(args) -> int:
    """The explorer in the browser; needs the ``app`` extra (Bokeh)."""
    try:
        from ..app.server import serve
    except ImportError as exc:
        raise BadInput(f"the explorer needs Bokeh: pip install -e \".[app]\" ({exc})") from None
    if not 0 <= args.port <= 65535:
        raise BadInput(f"--port {args.port}: give a TCP port from 0 (any free one) to 65535")
    import errno
    import socket

    try:
        socket.getaddrinfo(args.address, args.port, type=socket.SOCK_STREAM)
    except (OSError, UnicodeError, ValueError) as exc:
        raise BadInput(f"--address {args.address}: not an address of this machine ({exc})") from None
    if args.config:
        _load(args.config)  # bad input: one line, before any server starts
    try:
        serve(args.config, port=args.port, address=args.address, open_browser=not args.no_browser)
    except OSError as exc:
        if exc.errno not in (errno.EADDRINUSE, errno.EADDRNOTAVAIL, errno.EACCES):
            raise
        raise BadInput(f"--address {args.address} --port {args.port}: cannot listen there ({exc.strerror})") from None
    return EXIT_OK


# -------------------------------------------------------------------------- arguments

def _config_arg(p):
    p.add_argument("config")


def _model_args(p, v0: bool = True):
    p.add_argument("--model", choices=("lumped", "frame"),
                   help="the model: the paper's lumped racket, or the flexible frame (needs a spec sheet)")
    if v0:
        p.add_argument("--v0", type=float, help="ball speed [m/s] (default: model.params.v0)")


def _setup_simulate(p):
    _config_arg(p)
    _model_args(p)
    p.add_argument("--p", type=float, help="impact point [m] (default: simulation.p)")
    p.add_argument("--from-tip-cm", type=float, help="impact point [cm from the tip] (a config with a racket)")
    p.add_argument("--out", help="output folder (default results/<name>/simulate)")


def _setup_sweep(p):
    _config_arg(p)
    _model_args(p)
    p.add_argument("--out", help="output folder (default results/<name>/sweep)")


def _setup_modes(p):
    _config_arg(p)
    _model_args(p, v0=False)
    p.add_argument("--p", type=float, help="impact point [m] (default: simulation.p)")
    p.add_argument("--out", help="frame model: also draw the mode shapes into this folder (modes.png)")


def _setup_spec(p):
    _config_arg(p)
    _model_args(p)
    p.add_argument("--json", action="store_true", help="print one JSON object instead of the table")


def _setup_compare(p):
    p.add_argument("rackets", nargs="+", metavar="RACKET",
                   help="configs with a racket section (catalogue frames, spec sheets, fitted.yaml with a racket "
                        "section), all on one model")
    _model_args(p, v0=False)
    p.add_argument("--hits", help="hit distribution file (YAML, see docs/compare.md); or the flags below")
    p.add_argument("--mean-cm", type=float, help="mean impact point [cm from the tip, or from the face centre with "
                   "--relative-to face_centre] (default: each frame's face centre)")
    p.add_argument("--sd-cm", type=float, help="its standard deviation [cm] (default 3), truncated to the strung face")
    p.add_argument("--uniform-cm", type=float, nargs=2, metavar=("A", "B"),
                   help="instead: uniform from A to B [cm from the tip or from the face centre]")
    p.add_argument("--relative-to", choices=("tip", "face_centre"),
                   help="where 0 cm is for --mean-cm and --uniform-cm (default tip)")
    p.add_argument("--across-sd-cm", type=float, help="spread across the face [cm]: recorded only (planar model)")
    p.add_argument("--speed", type=float, help="ball speed [m/s] (default: each racket's v0); with --speed-sd the mean")
    p.add_argument("--speed-sd", type=float, help="standard deviation of the ball speed [m/s] (a normal)")
    p.add_argument("--points", type=int, default=81, help="quadrature nodes along the face (odd; default 81)")
    p.add_argument("--out", help="output folder (default results/compare/<hits name>)")


def _setup_solve(p):
    _config_arg(p)
    p.add_argument("--out", help="output folder (default results/<name>)")
    p.add_argument("--report", action="store_true", help="also write the sensitivity report")


def _setup_pareto(p):
    _config_arg(p)
    p.add_argument("--out", help="output folder (default results/<name>/pareto)")


def _setup_report(p):
    p.add_argument("target", help="a solve's output folder, or a config file")
    p.add_argument("--out", help="output folder (default: DIR itself, or results/<name>/report)")


def _setup_batch(p):
    p.add_argument("study", help="study file (YAML)")
    p.add_argument("--workers", type=int, help="worker processes (default: the number of cores)")
    p.add_argument("--resume", action="store_true", help="skip the cases already finished")
    p.add_argument("--scheduler", help="address of a Dask scheduler (needs the dask extra)")
    p.add_argument("--out", help="output folder (default results/<study name>)")


def _setup_fit(p):
    p.add_argument("measurements", help="measurement file (YAML)")
    p.add_argument("--out", help="output folder (default results/<name>/fit)")


def _setup_reproduce(p):
    p.add_argument("--out", help="output folder (default results/reproduce)")


def _setup_explore(p):
    p.add_argument("config", nargs="?", help="config to explore (default: the paper's racket)")
    p.add_argument("--port", type=int, default=5006, help="TCP port (default 5006; 0: any free port)")
    p.add_argument("--address", default="127.0.0.1", help="address to bind to (default 127.0.0.1: this machine)")
    p.add_argument("--no-browser", action="store_true", help="do not open a browser")


#: Every subcommand, in the order of ``racketopt --help``.
COMMANDS: tuple[Command, ...] = (
    Command("simulate", "one impact: time series and summary", _setup_simulate, cmd_simulate),
    Command("sweep", "sweet-spot curve, sweet spot and width", _setup_sweep, cmd_sweep),
    Command("modes", "natural frequencies, damping and nodes", _setup_modes, cmd_modes),
    Command("spec", "the racket's spec sheet and its three sweet spots (bench units)", _setup_spec,
            cmd_spec),
    Command("compare", "several rackets side by side for one player's hits (needs racket sections)",
            _setup_compare, cmd_compare),
    Command("solve", "solve the config's design problem", _setup_solve, cmd_solve),
    Command("pareto", "the trade-off front of the design's objective against one or two of its bounds",
            _setup_pareto, cmd_pareto),
    Command("match", "the least lead that gives TARGET the mass, balance and swingweight of REFERENCE",
            setup_match, cmd_match),
    Command("report", "sensitivity report of a solved design (DIR) or any design (CONFIG)", _setup_report,
            cmd_report),
    Command("batch", "a scripted study of many runs", _setup_batch, cmd_batch),
    Command("fit", "calibrate model parameters (or, with model.kind: frame, the frame) to measurements", _setup_fit,
            cmd_fit),
    Command("reproduce", "the paper's Figures 5-7 and its claims, checked", _setup_reproduce, cmd_reproduce),
    Command("validate", "check a config without running it", _config_arg, cmd_validate),
    Command("explore", "a live view of a design in the browser (needs the app extra)", _setup_explore,
            cmd_explore),
)
