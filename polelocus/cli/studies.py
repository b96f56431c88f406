"""Design-study commands: optimise, grid, sweep, status (registered by :func:`register`).

``STUDY`` is a study file (a model file with ``[study]``, ``[design]``, ``[objectives]``,
``[algorithm]``, ``[execution]``, ``[sweep]`` tables), a model file or a preset (the default
study of that model). Every evaluation is stored in ``DIR/study.sqlite`` the moment it
finishes; running a command again reuses what is stored and resumes an interrupted study.
"""

import json
import os

from polelocus.cli.common import add_filter, add_quiet, add_workers, labelled_bars
from polelocus.errors import ParameterError

STUDY_FILE = "study.json"


def _load(args):
    from polelocus.studies.spec import load_study
    study = load_study(args.study)
    changes = {}
    if getattr(args, "workers", None) is not None:
        changes["workers"] = args.workers
    if getattr(args, "scheduler", None) is not None:
        changes["scheduler"] = args.scheduler
    if changes:
        study = study.replace(execution=study.execution.replace(**changes))
    if getattr(args, "filter", None) is not None:
        study = study.replace(study=study.study.replace(filter=args.filter))
    if getattr(args, "quick", False):
        from polelocus.studies.spec import quick
        study = quick(study)
    return study


def _runner(args, study):
    from polelocus.studies.design import StudyRunner
    from polelocus.views.files import write_json
    runner = StudyRunner(study, args.output, progress=labelled_bars("", args.quiet, unit="run"))
    write_json(os.path.join(args.output, STUDY_FILE), study.to_dict())
    return runner


def _run(args, part):
    from polelocus.studies.design import design_study
    from polelocus.views.studies import write_design_study
    study = _load(args)
    runner = _runner(args, study)
    try:
        ds = design_study(runner, run_grid=part == "grid", run_search=part == "optimise",
                          run_sweep=False)
    finally:
        runner.close()
    outdir = os.path.join(args.output, part)
    write_design_study(outdir, ds)
    res = ds.results
    for v, r in ds.recommended_by_speed().items():
        dl, dt = res.delta[r]
        print(f"{v:g} km/h: recommended {res.designs[r]}: delta_sigma leading {dl:+.1f} %, "
              f"trailing {dt:+.1f} %")
    fails = res.failures()
    if fails:
        print(f"{len(fails)} evaluations failed (listed in {outdir}/designs/failures.csv)")
    print(f"{ds.computed} evaluations computed, {ds.reused} reused from the store")
    print(f"wrote {outdir}")
    return 0


def _cmd_grid(args):
    return _run(args, "grid")


def _cmd_optimise(args):
    return _run(args, "optimise")


def _cmd_sweep(args):
    from polelocus.studies.design import (collect, parameter_sweep, pick_design, row_design,
                                          speed_sweep)
    from polelocus.studies.spec import Design
    from polelocus.views.studies import write_parameter_sweep, write_speed_sweep
    study = _load(args)
    runner = _runner(args, study)
    sw = study.sweep
    try:
        if sw.design == "given":
            design, rule = Design.periodic(sw.offset, sw.value), "given in [sweep]"
        else:
            results = collect(runner)
            if results is None:
                raise ParameterError("sweep.design", "'pareto' needs a grid or a search in "
                                     f"{args.output} first (polelocus grid/optimise), or "
                                     "design = 'given' with offset and value")
            r = pick_design(results)
            design = row_design(results, r)
            rule = (f"Pareto design at {results.speeds[0]:g} km/h with the smallest "
                    "max(delta_sigma_leading, delta_sigma_trailing)")
        outdir = os.path.join(args.output, "sweep")
        sweep = speed_sweep(runner, design, rule)
        write_speed_sweep(outdir, sweep)
        print(f"speed and spacing sweep of {design.label()} ({rule})")
        if sw.parameter is not None:
            ps = parameter_sweep(runner, design, sw.parameter, sw.values)
            write_parameter_sweep(os.path.join(outdir, "parameter"), ps)
    finally:
        runner.close()
    print(f"wrote {outdir}")
    return 0


def status(folder):
    """Done, failed and to-do counts of a study folder.

    Parameters
    ----------
    folder : str

    Returns
    -------
    list of str
        Lines to print.

    Raises
    ------
    ParameterError
        The folder holds no study.
    """
    from polelocus._version import __version__
    from polelocus.runtime.store import Store
    from polelocus.studies.design import STORE_NAME
    from polelocus.studies.evaluate import transient_case
    from polelocus.studies.spec import Design, Study
    path = os.path.join(folder, STORE_NAME)
    spec = os.path.join(folder, STUDY_FILE)
    if not (os.path.isfile(path) and os.path.isfile(spec)):
        raise ParameterError("DIR", f"{folder!r} holds no study (no {STORE_NAME} and "
                             f"{STUDY_FILE}); allowed: a folder written by polelocus "
                             "optimise, grid or sweep")
    with open(spec, encoding="utf-8") as fh:
        study = Study.from_dict(json.load(fh))
    store = Store(path, __version__)
    lines = [f"study {study.study.name!r} in {folder}"]
    for kind, c in sorted(store.counts().items()):
        lines.append(f"  stored {kind:10s} done {c.get('done', 0):5d}  failed "
                     f"{c.get('failed', 0):5d}")
    foreign = store.foreign_records()
    if foreign:
        lines.append(f"  {foreign} records from another polelocus version (not reused)")
    if study.design.layout == "periodic":
        designs = [Design.periodic(d, c) for d in study.design.offsets
                   for c in study.design.values]
        keys = [transient_case(study, d, v).key for v in study.speeds for d in designs]
        found = store.get_many(keys)
        failed = sum(r.status != "done" for r in found.values())
        lines.append(f"  grid: {len(keys)} evaluations: done {len(found) - failed}, failed "
                     f"{failed}, to do {len(keys) - len(found)}")
    failures = store.records(status="failed")
    for r in failures[:10]:
        lines.append(f"  failed {r.kind} {r.key[:12]}: {r.reason}")
    if len(failures) > 10:
        lines.append(f"  ... and {len(failures) - 10} more failures")
    return lines


def _cmd_status(args):
    for line in status(args.dir):
        print(line)
    return 0


EXAMPLES = {
    "optimise": "examples:\n  polelocus optimise my-study.toml -o reports/design\n"
                "  polelocus optimise en50318-ac-simple --quick -o reports/quick\n"
                "  polelocus optimise my-study.toml --scheduler tcp://10.0.0.5:8786 -o "
                "reports/design",
    "grid": "examples:\n  polelocus grid my-study.toml -o reports/design\n"
            "  polelocus grid en50318-ac-simple --quick -o reports/quick",
    "sweep": "examples:\n  polelocus sweep my-study.toml -o reports/design",
    "status": "examples:\n  polelocus status reports/design",
}


def _add_study(sp):
    sp.add_argument("study", metavar="STUDY",
                    help="a study file (a model file with study tables), a model file or a "
                         "preset (its default study)")
    sp.add_argument("-o", "--output", required=True, metavar="DIR",
                    help="study folder: the store (study.sqlite) and every output; a folder "
                         "holding another study is refused")
    add_workers(sp)
    sp.add_argument("--scheduler", metavar="ADDRESS",
                    help="run the evaluations on a Dask distributed cluster, e.g. "
                         "tcp://127.0.0.1:8786 (needs pip install 'polelocus[dask]')")
    sp.add_argument("--quick", action="store_true",
                    help="coarse design space (offsets every 5 m, values every 130 N s/m), "
                         "a small search (population 8, 3 generations) and 3 sweep speeds")
    add_filter(sp)
    sp.set_defaults(filter=None)
    add_quiet(sp)


def register(sub):
    """Add the design-study commands to the ``sub`` parsers.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The sub-command group of the main parser.
    """
    sp = sub.add_parser("optimise", help="NSGA-II search for the Pareto-optimal dampers",
                        description="Multi-objective search (NSGA-II) of the damper offset "
                        "and value minimising the 0-20 Hz contact-force standard deviations "
                        "of the leading and trailing pantographs at each study speed; "
                        "Pareto front, figures and tables.", epilog=EXAMPLES["optimise"])
    _add_study(sp)
    sp.set_defaults(func=_cmd_optimise)

    sp = sub.add_parser("grid", help="evaluate the whole design space (delta_sigma maps)",
                        description="Evaluate every design of the design space at each study "
                        "speed: delta_sigma maps, Pareto front, pole-metric screening.",
                        epilog=EXAMPLES["grid"])
    _add_study(sp)
    sp.set_defaults(func=_cmd_grid)

    sp = sub.add_parser("sweep", help="speed and spacing sweep of one design",
                        description="The speed and pantograph-spacing sweep of one design "
                        "(given in [sweep], or the recommended Pareto design of a grid or "
                        "search already in DIR), and an optional model-parameter sweep.",
                        epilog=EXAMPLES["sweep"])
    _add_study(sp)
    sp.set_defaults(func=_cmd_sweep)

    sp = sub.add_parser("status", help="done, failed and to-do evaluations of a study folder",
                        description="Count the stored evaluations of a study folder: done, "
                        "failed (with reasons) and to do.", epilog=EXAMPLES["status"])
    sp.add_argument("dir", metavar="DIR", help="a study folder")
    sp.set_defaults(func=_cmd_status)
