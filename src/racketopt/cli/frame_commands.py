"""The frame model's side of the commands that take a frame config (docs/frame.md, section 7).

Each handler is called by its command in :mod:`.commands` once the config is loaded and known
to be a frame config; like those, it raises on bad input and returns the exit code.
"""

from __future__ import annotations

from ..errors import EXIT_OK, BadInput
from ..io.files import check_output_folder
from ..io.lock import run_lock


def frame_modes_command(cfg, args) -> int:
    """``modes`` of a frame config: the free and hand-held modes, and with ``--out`` their shapes (modes.png)."""
    from ..analysis.frame_outputs import frame_modes_lines, write_frame_modes_figure

    if args.p is not None:
        raise BadInput(f"{cfg.source}: --p: the frame's modes (free, and in the hand) take no impact point")
    out = None if args.out is None else check_output_folder(args.out, files=("modes.png",))
    print(f"{cfg.name}: bending modes, free frame and hand-held frame")
    print("\n".join(frame_modes_lines(cfg)))
    if out is not None:
        with run_lock(out):
            write_frame_modes_figure(cfg, out / "modes.png")
        print(f"wrote {out}/modes.png")
    return EXIT_OK


def solve_frame_command(cfg, args, out_dir, failed) -> int:
    """``solve`` of a frame config: exit 0 optimal (constraints holding as written), 3 otherwise.

    ``out_dir`` and ``failed`` are the command line's output-folder check and exit-3 reporter.
    """
    from ..optimize.frame_outputs import frame_solve_lines, write_frame_solve
    from ..optimize.frame_solve import check_design, solve_frame

    if cfg.frame_design is None:
        raise BadInput(f"{cfg.source}: design: a solve needs a design section (objective, variables)")
    space = check_design(cfg)                      # bad bounds refused before any work
    report = ("report.html", "report.md", "sensitivity.csv", "report_frame_sensitivity.png") if args.report else ()
    out = out_dir(args, cfg.name, files=("result.json", "curves.csv", "sweet_spot.png", "recipe.md", "customised.yaml")
                  + report)
    with run_lock(out):
        from ..customise.match import explain_design

        result = solve_frame(cfg, space)
        record = write_frame_solve(cfg, result, out, explain=explain_design)
        print("\n".join(frame_solve_lines(record)))
        print(f"wrote {out}/{', '.join(record['written'])}")
        if args.report:
            from ..report.frame_report import write_frame_report
            write_frame_report(cfg, out, result, record, log=lambda m: print(f"  {m}"))
            print(f"wrote {out}/report.html, report.md, sensitivity.csv, report_frame_sensitivity.png")
    if record["status"] == "failed" and record.get("unreachable"):
        return failed(f"solve failed: no lead reaches the spec-sheet bounds: {'; '.join(record['unreachable']['reasons'])}"
                      f" (IPOPT {record['ipopt_status']})")
    if record["status"] == "failed":
        return failed(f"solve failed: IPOPT {record['ipopt_status']}, or a constraint does not hold as written")
    recipe = record.get("recipe") or {}
    if recipe and not recipe.get("usable", True):  # as on the lumped model: nothing to build, nothing to act on
        return failed(f"solve optimal, but there is no recipe to build: {recipe.get('not_usable_because')}")
    return EXIT_OK

