"""A discrete NSGA-II driver: the caller evaluates each generation in one batch.

:func:`nsga2` searches a grid of integer variables (variable ``i`` takes ``0 ..
levels[i] - 1``; the caller maps them to damper positions and values) with pymoo's NSGA-II,
kept discrete as the pymoo docs do it (integer random sampling, SBX and polynomial
mutation followed by rounding, duplicate elimination). It drives pymoo through
``ask`` / ``tell``, so each generation's new designs reach ``evaluate`` as one array (the
caller may run them in parallel), and it remembers every design it has evaluated: no
design is evaluated twice in a run. The result, :class:`NsgaResult`, holds every distinct
design evaluated and the Pareto front over all of them (:func:`.pareto.non_dominated`).

pymoo is imported inside :func:`nsga2` only (``pip install pymoo``).
"""

from collections.abc import Mapping
from dataclasses import dataclass, field
import numbers
from types import MappingProxyType

import numpy as np

from polelocus.contract import Result
from polelocus.errors import ParameterError
from polelocus.studies.pareto import non_dominated

__all__ = ["NsgaResult", "nsga2", "OPTIONS"]

#: The algorithm settings a study file may give, with their defaults (read-only): SBX
#: crossover probability (per mating) and distribution index, polynomial-mutation
#: probability (per offspring; each variable then mutates with probability
#: ``min(0.5, 1 / n_var)``) and distribution index. The defaults are those of pymoo's
#: integer example: low indices spread children over several levels, so rounding gives
#: back the parents less often than with NSGA2's own (SBX 15 at 0.9, PM 20 at 0.9). With
#: them, ZDT1 at 101 levels came closer to its front in the same budget, and a 5-level
#: grid gave more new designs per generation.
OPTIONS = MappingProxyType({"crossover_prob": 1.0, "crossover_eta": 3.0,
                            "mutation_prob": 1.0, "mutation_eta": 3.0})
#: Allowed values (the bounds of ``[algorithm]`` in the study file, polelocus.studies.spec).
_ALLOWED = {"crossover_prob": ("[0, 1]", lambda v: 0.0 <= v <= 1.0),
            "crossover_eta": ("(0, 1000]", lambda v: 0.0 < v <= 1e3),
            "mutation_prob": ("[0, 1]", lambda v: 0.0 <= v <= 1.0),
            "mutation_eta": ("(0, 1000]", lambda v: 0.0 < v <= 1e3)}


@dataclass(frozen=True, eq=False)
class NsgaResult(Result):
    """Every distinct design a discrete NSGA-II run evaluated, and its Pareto front.

    Attributes
    ----------
    X : ndarray of int, shape (n, n_var)
        The designs, in the order they were evaluated: ``X[k, i]`` is the level
        (``0 .. levels[i] - 1``) of variable ``i``.
    F : ndarray of float, shape (n, n_obj)
        Their objectives as ``evaluate`` returned them (minimised, in the caller's units);
        a row of NaN for a failed evaluation.
    generation : ndarray of int, shape (n,)
        The generation in which each design was first asked for: 1 is the random initial
        population, ``generations`` the last.
    front : ndarray of bool, shape (n,)
        :func:`polelocus.studies.pareto.non_dominated` of ``F``: the Pareto front over
        every evaluated design (not only pymoo's final population); never a failed one.
    n_evaluations : int
        Designs evaluated, ``n`` (each once).
    seed : int
        Seed of the run (pymoo's ``seed=``): the same seed gives the same result.
    population : int
        Population size.
    generations : int
        Generations asked for, the initial population included.
    generations_run : int
        Generations actually run: fewer than ``generations`` when pymoo's duplicate
        elimination found no new offspring (a small grid nearly exhausted) and stopped.
    levels : tuple of int
        Number of levels of each variable.
    options : dict of str to float
        The algorithm settings used (:data:`OPTIONS` updated with the caller's).
    """

    X: np.ndarray
    F: np.ndarray
    generation: np.ndarray
    front: np.ndarray
    n_evaluations: int
    seed: int
    population: int
    generations: int
    generations_run: int
    levels: tuple[int, ...]
    options: dict[str, float] = field(default_factory=dict)


def _integer(name, value, low):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ParameterError(name, f"must be an integer >= {low}, got {value!r}")
    if value < low:
        raise ParameterError(name, f"must be >= {low}, got {value}")
    return int(value)


def _check_levels(levels):
    try:
        levels = tuple(levels)
    except TypeError:
        raise ParameterError("levels", f"must be a sequence of integers >= 2, "
                             f"got {levels!r}") from None
    if not levels:
        raise ParameterError("levels", "must name at least one variable, got none")
    return tuple(_integer(f"levels[{i}]", n, 2) for i, n in enumerate(levels))


def _check_options(options):
    if options is None:
        return dict(OPTIONS)
    if not isinstance(options, Mapping):
        raise ParameterError("algorithm", f"options must be a mapping, got {options!r}")
    settings = dict(OPTIONS)
    for key, value in options.items():
        if key not in OPTIONS:
            raise ParameterError(f"algorithm.{key}",
                                 "unknown option; allowed: " + ", ".join(OPTIONS))
        allowed, ok = _ALLOWED[key]
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or not ok(value):
            raise ParameterError(f"algorithm.{key}",
                                 f"must be a number in {allowed}, got {value!r}")
        settings[key] = float(value)
    return settings


def _evaluated(evaluate, X, n_obj):
    """``evaluate(X)`` as a float array (k, n_obj), failed rows all NaN."""
    F = np.asarray(evaluate(X.copy()), dtype=float)
    if F.ndim != 2 or F.shape[0] != X.shape[0] or F.shape[1] < 1 \
            or (n_obj is not None and F.shape[1] != n_obj):
        want = f"({X.shape[0]}, {n_obj if n_obj is not None else 'n_obj'})"
        raise ParameterError("evaluate", f"must return an array of shape {want}, "
                             f"got shape {F.shape}")
    failed = np.isnan(F).any(axis=1)
    if np.isinf(F[~failed]).any():
        raise ParameterError("evaluate", "returned an infinite objective; "
                             "return a row of NaN for a failed evaluation")
    F[failed] = np.nan
    return F


def _pymoo():
    try:
        from pymoo.algorithms.moo.nsga2 import NSGA2
        from pymoo.core.evaluator import Evaluator
        from pymoo.core.problem import Problem
        from pymoo.operators.crossover.sbx import SBX
        from pymoo.operators.mutation.pm import PM
        from pymoo.operators.repair.rounding import RoundingRepair
        from pymoo.operators.sampling.rnd import IntegerRandomSampling
        from pymoo.problems.static import StaticProblem
    except ImportError:
        raise ImportError("polelocus.studies.nsga.nsga2 needs pymoo: "
                          "pip install pymoo") from None
    return (NSGA2, Evaluator, Problem, SBX, PM, RoundingRepair, IntegerRandomSampling,
            StaticProblem)


def nsga2(evaluate, levels, *, population=20, generations=10, seed=1, options=None,
          progress=None):
    """Search a grid of integer variables with NSGA-II, one batch per generation.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(X) -> F``: ``X`` is an int array (k, n_var) of designs not evaluated
        before in this run (a whole generation's new designs, so they may be run in
        parallel), ``F`` a float array (k, n_obj) of their objectives, every one
        minimised. A row with a NaN marks a failed evaluation: that design is kept out
        of the front (pymoo sees it as infeasible, worse than every design that ran).
        Infinite objectives are an error.
    levels : sequence of int
        Number of levels of each variable, each >= 2: variable ``i`` takes the
        integers ``0 .. levels[i] - 1``.
    population : int, optional
        Population size, >= 4 (``algorithm.population``).
    generations : int, optional
        Generations, >= 1, the random initial population included
        (``algorithm.generations``): at most ``population * generations`` evaluations.
    seed : int, optional
        Seed, >= 0 (``algorithm.seed``): the same seed gives the same result.
    options : dict, optional
        Algorithm settings from a study file; the keys of :data:`OPTIONS`
        (``crossover_prob``, ``mutation_prob`` in [0, 1]; ``crossover_eta``,
        ``mutation_eta`` in (0, 1000]); missing keys take the defaults there.
    progress : callable, optional
        ``progress(generation, generations)``, called after each generation has been
        evaluated and told to pymoo (``generation`` from 1; it stops short of
        ``generations`` when the run ends early).

    Returns
    -------
    NsgaResult
        Every distinct design evaluated, in evaluation order, its objectives, the
        generation it was first asked in, and the Pareto front over all of them.

    Raises
    ------
    ParameterError
        Bad ``levels``, ``population``, ``generations``, ``seed`` or an unknown or
        out-of-range option (named ``algorithm.<key>``), all before any evaluation; or
        ``evaluate`` returned an array of the wrong shape or an infinite objective.
    ImportError
        pymoo is not installed.

    Notes
    -----
    Variables stay integers throughout: ``IntegerRandomSampling``, then ``SBX`` and
    ``PM`` on floats followed by ``RoundingRepair``, with ``eliminate_duplicates=True``
    (pymoo docs, "discrete variables"). A failed design has an inequality constraint
    violated (``G = 1``; 0 for the others), so NSGA-II ranks it after every design that
    ran and NaN never reaches its sorting (its stand-in objectives, +inf, are not read).
    Designs pymoo offers again in a later generation take their objectives from the
    run's record instead of being evaluated again. On a small grid the duplicate
    elimination can run out of new offspring; pymoo then stops early, and
    ``generations_run`` says so.
    """
    levels = _check_levels(levels)
    population = _integer("algorithm.population", population, 4)
    generations = _integer("algorithm.generations", generations, 1)
    seed = _integer("algorithm.seed", seed, 0)
    settings = _check_options(options)
    if not callable(evaluate):
        raise ParameterError("evaluate", f"must be callable, got {evaluate!r}")
    (NSGA2, Evaluator, Problem, SBX, PM, RoundingRepair, IntegerRandomSampling,
     StaticProblem) = _pymoo()

    upper = np.array(levels) - 1
    # n_obj is known after the first evaluation; pymoo reads it only when values are set
    problem = Problem(n_var=len(levels), n_obj=1, n_ieq_constr=1, xl=np.zeros_like(upper),
                      xu=upper, vtype=int)
    algorithm = NSGA2(
        pop_size=population, sampling=IntegerRandomSampling(),
        crossover=SBX(prob=settings["crossover_prob"], eta=settings["crossover_eta"],
                      vtype=float, repair=RoundingRepair()),
        mutation=PM(prob=settings["mutation_prob"], eta=settings["mutation_eta"],
                    vtype=float, repair=RoundingRepair()),
        eliminate_duplicates=True)
    algorithm.setup(problem, termination=("n_gen", generations), seed=seed, verbose=False)

    index = {}                       # design tuple -> row of the record
    X_rows, F_rows, gen_rows = [], [], []
    n_obj = None
    run = 0
    while algorithm.has_next():
        pop = algorithm.ask()
        if pop is None:              # no new offspring: pymoo has ended the run
            break
        run += 1
        X = np.asarray(pop.get("X")).round().astype(np.int64)
        new = []
        for x in map(tuple, X.tolist()):
            if x not in index:
                index[x] = len(X_rows) + len(new)
                new.append(x)
        if new:
            X_new = np.array(new, dtype=np.int64)
            F_new = _evaluated(evaluate, X_new, n_obj)
            if n_obj is None:
                n_obj = F_new.shape[1]
                problem.n_obj = n_obj
            X_rows.extend(X_new)
            F_rows.extend(F_new)
            gen_rows.extend([run] * len(new))
        F = np.array([F_rows[index[x]] for x in map(tuple, X.tolist())])
        failed = np.isnan(F).any(axis=1)
        F[failed] = np.inf           # never read: infeasible designs are ranked by G
        G = failed.astype(float)[:, None]
        Evaluator().eval(StaticProblem(problem, F=F, G=G), pop)
        algorithm.tell(infills=pop)
        if progress is not None:
            progress(run, generations)

    F_all = np.array(F_rows, dtype=float).reshape(len(F_rows), n_obj or 0)
    return NsgaResult(
        X=np.array(X_rows, dtype=np.int64).reshape(len(X_rows), len(levels)), F=F_all,
        generation=np.array(gen_rows, dtype=np.int64),
        front=non_dominated(F_all) if n_obj else np.zeros(0, dtype=bool),
        n_evaluations=len(X_rows), seed=seed, population=population,
        generations=generations, generations_run=run, levels=levels, options=settings)
