"""``racketopt match``: its arguments and its handler (split from :mod:`.commands` to keep each short).

The least lead on a racket that gives it a reference racket's mass, balance and swingweight, or
numbers asked for with ``--target-*`` (docs/customise.md).
"""

from __future__ import annotations

from ..errors import EXIT_OK, BadInput, ConfigError
from ..io.lock import run_lock

#: The range of a match's tolerances (mass [g], balance [cm], swingweight [kg cm^2]) and the least recipe
#: resolution [g]: below 0.001 no bench measures, and the match's scaled misses would overflow.
MATCH_TOLERANCE = (1e-3, 1e3)
#: The number each ``--target-*`` option asks for: mass [g], balance [cm from the butt], swingweight [kg cm^2].
TARGET_FLAGS = {"mass_g": "--target-mass-g", "balance_cm": "--target-balance-cm", "swingweight_kgcm2": "--target-sw"}


def setup_match(p):
    """The arguments of ``match``."""
    p.add_argument("reference", metavar="REFERENCE", help="the racket to match (a config with a racket section); "
                   "with --target-* numbers instead, the racket that gets the lead")
    p.add_argument("target", metavar="TARGET", nargs="?",
                   help="the racket that gets the lead (a config with a racket section)")
    p.add_argument("--target-sw", type=float, help="instead of REFERENCE: the swingweight to reach [kg cm^2]")
    p.add_argument("--target-balance-cm", type=float, help="instead of REFERENCE: the balance to reach [cm from the butt]")
    p.add_argument("--target-mass-g", type=float, help="instead of REFERENCE: the mass to reach [g] (default: free)")
    p.add_argument("--max-places", type=int, default=3,
                   help="most places that get lead (default 3; what one more would buy is printed)")
    p.add_argument("--positions", default="12_oclock,3_9_oclock,throat,handle,butt_cap",
                   help="lead positions on the target, comma-separated (default: %(default)s)")
    p.add_argument("--max-g", type=float, default=20.0, help="most lead per position [g] (default 20)")
    p.add_argument("--tol-mass-g", type=float, default=1.0, help="mass tolerance [g] (default 1)")
    p.add_argument("--tol-balance-cm", type=float, default=0.1, help="balance tolerance [cm] (default 0.1)")
    p.add_argument("--tol-swingweight", type=float, default=1.0, help="swingweight tolerance [kg cm^2] (default 1)")
    p.add_argument("--resolution-g", type=float, default=0.5, help="lead is cut to multiples of this [g] (default 0.5)")
    p.add_argument("--out", help="output folder (default results/<target name>_matched)")



def _match_targets(args) -> dict:
    """The numbers ``--target-*`` ask for (mass_g [g], balance_cm [cm], swingweight_kgcm2), checked."""
    asked = {k: (flag, getattr(args, flag[2:].replace("-", "_"))) for k, flag in TARGET_FLAGS.items()}
    for flag, value in asked.values():
        if value is not None and (not value > 0 or value == float("inf")):
            raise BadInput(f"{flag}: must be a positive number (got {value})")
    return {k: value for k, (_flag, value) in asked.items() if value is not None}


def _check_targets(targets: dict, target) -> None:
    """Each ``--target-*`` number within a racket's range (a balance on TARGET's frame), before any work.

    A unit slip gets the hint a config's spec sheet gets (``--target-balance-cm 330``: mm? give cm: 330 mm
    is 33 cm), by :func:`racketopt.config.yamltree.bench_number`.

    Parameters
    ----------
    targets : dict
        ``mass_g`` [g], ``balance_cm`` [cm from the butt] and ``swingweight_kgcm2`` [kg cm^2], as asked.
    target : Config
        The racket that gets the lead (its frame's length bounds the balance).
    """
    from ..config.yamltree import Tree, bench_number

    length_cm = target.racket.geometry.length * 100
    for name, value in targets.items():
        try:
            bench_number(Tree({}, {}, "match"), name, value, length_cm, f"racket.length_cm of {target.source}")
        except ConfigError as exc:
            raise BadInput(f"{TARGET_FLAGS[name]}: {exc.message}") from None


def run_match(args, load, out_dir, failed, files) -> int:
    """``match``: exit 0 matched, 3 not (the reason on stderr), 2 bad input.

    ``load``, ``out_dir`` and ``failed`` are the command line's config loader, output-folder check
    and exit-3 reporter; ``files`` the names the command writes.
    """
    from ..report.match import match_and_write

    targets = _match_targets(args)
    if args.target is None and not targets:
        raise BadInput("match: give REFERENCE and TARGET, or the numbers to reach (--target-sw, "
                       "--target-balance-cm, --target-mass-g) and TARGET")
    if args.target is not None and targets:
        raise BadInput("match: give either a REFERENCE racket or --target-* numbers, not both")
    max_places = args.max_places
    if max_places is not None and not 1 <= max_places <= 7:
        raise BadInput(f"--max-places: give 1 to 7 places (got {max_places})")
    if targets:
        reference, target = targets, load(args.reference)
        checked = ((target, "TARGET"),)
    else:
        reference, target = load(args.reference), load(args.target)
        checked = ((reference, "REFERENCE"), (target, "TARGET"))
    for cfg, which in checked:
        if cfg.racket is None:
            raise BadInput(f"{cfg.source}: racket: {which} needs a racket section (its frame: where lead sits)")
    _check_targets(targets, target)
    positions = [n.strip() for n in args.positions.split(",") if n.strip()]
    from ..config.customise_section import MAX_LEAD_G

    for name, value, lo, hi in (("--max-g", args.max_g, 0.0, MAX_LEAD_G),
                                ("--tol-mass-g", args.tol_mass_g, *MATCH_TOLERANCE),
                                ("--tol-balance-cm", args.tol_balance_cm, *MATCH_TOLERANCE),
                                ("--tol-swingweight", args.tol_swingweight, *MATCH_TOLERANCE),
                                ("--resolution-g", args.resolution_g, MATCH_TOLERANCE[0], 20.0)):
        if not value > 0 or value != value or value == float("inf"):
            raise BadInput(f"{name}: must be a positive number (got {value})")
        if not lo <= value <= hi:
            why = "the most lead per position of a design" if name == "--max-g" else "what a bench can use"
            raise BadInput(f"{name}: must be {lo:g} to {hi:g} (got {value:g}): {why}")
    from ..customise.match import check_positions

    check_positions(target, positions)
    out = out_dir(args, f"{target.name}_matched", files=files)
    tolerances = {"mass_g": args.tol_mass_g, "balance_cm": args.tol_balance_cm,
                  "swingweight_kgcm2": args.tol_swingweight}
    with run_lock(out):
        result = match_and_write(reference, target, out, positions, args.max_g, tolerances, args.resolution_g,
                                 max_places=max_places)
    return EXIT_OK if result.status == "matched" else failed(f"match {result.status}: {result.message}")
