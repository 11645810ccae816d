"""
Throughput of the model: simulated seconds per wall second, rhs cost, node tick cost.

Two cases, both started from the parameter file's initial state (``as_given``: lines
straight and unstretched; ``equilibrium``: the static solve):

* ``paper11``: config/paper_11_three_lines_in_waves.yaml as it is (3 lines of 10 masses);
* ``lines8x100``: the same sphere, lines and wave with 8 lines of 100 masses each, evenly
  spaced in azimuth with their anchors 12 m from the axis (built here from the §11 file).

For each case it prints the cost of one ``MooringModel.rhs`` evaluation (best of three
batches; in microseconds, and per lumped mass), then for every ``integrator.method`` that
the configuration schema accepts: simulated seconds per wall second of a run of
``--seconds`` simulated seconds (best of ``--repeats`` runs), steps and rhs evaluations of
that run, and the node's stepping cost, the wall time of one
``integrate.Stepper.advance_to`` by a ``--tick`` (0.02 s, the node's 50 Hz publish tick):
median, 10th to 90th percentile and largest, over all ticks of all runs.  The runs are
made of those ticks, exactly as the node steps.  A method whose first run passes
``--limit`` wall seconds is stopped there and reported as skipped, with the simulated time
it reached.  Overflow in rejected trial steps of the explicit methods (8 x 100 case) is
not reported; a non-finite accepted state stops the Stepper and is reported as failed.

The machine's load average is printed first: the numbers mean little on a busy machine.

Run from the repository root: ``python bench/throughput.py`` (``--help`` for options).
"""
import argparse
import math
import os
from pathlib import Path
import sys
import time

import numpy as np
import scipy

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from buoy_mooring_ros.interface import parameter_files  # noqa: E402
from buoy_mooring_ros.interface import parameters  # noqa: E402
from buoy_mooring_ros.interface import schema  # noqa: E402
from buoy_mooring_ros.model import equilibrium  # noqa: E402
from buoy_mooring_ros.model import integrate  # noqa: E402
from buoy_mooring_ros.model.assembly import MooringModel  # noqa: E402

PAPER_11 = Path(__file__).resolve().parents[1] / 'config' / 'paper_11_three_lines_in_waves.yaml'
CASES = ('paper11', 'lines8x100')
ANCHOR_RADIUS = 12.0    # m, anchors of the 8-line case (as in §11)


def allowed_methods() -> tuple:
    """Return the ``integrator.method`` choices of the configuration schema."""
    spec = next(s for s in schema.GLOBAL_PARAMETERS if s.name == 'integrator.method')
    return spec.choices


def paper11_params() -> dict:
    """Return the flat parameters of the §11 file."""
    return parameter_files.load_parameter_file(PAPER_11)


def eight_lines_params(lines: int = 8, masses: int = 100) -> dict:
    """
    Return §11's parameters with ``lines`` lines of ``masses`` masses, evenly spaced.

    Every line copies §11's line a1 (length, diameter, E, mass per length, damping, ...);
    line ``k`` is anchored on the seabed at azimuth 2 pi k / ``lines`` from +x, 12 m from
    the axis.
    """
    params = paper11_params()
    template = {key.split('.', 2)[2]: value for key, value in params.items()
                if key.startswith('line.a1.')}
    flat = {key: value for key, value in params.items() if not key.startswith('line.')}
    names = [f'l{k}' for k in range(lines)]
    flat['lines'] = names
    for k, name in enumerate(names):
        azimuth = 2.0 * math.pi * k / lines
        for key, value in template.items():
            flat[f'line.{name}.{key}'] = value
        flat[f'line.{name}.end_point'] = [ANCHOR_RADIUS * math.cos(azimuth),
                                          ANCHOR_RADIUS * math.sin(azimuth), 0.0]
        flat[f'line.{name}.masses'] = masses
    return flat


def build(case: str) -> MooringModel:
    """Return the model of ``case`` (one of CASES)."""
    params = paper11_params() if case == 'paper11' else eight_lines_params()
    return MooringModel(parameters.from_params(params))


def start_state(model: MooringModel) -> np.ndarray:
    """Return the configured initial state (``initial_state`` of the parameters)."""
    if model.config.initial_state == 'equilibrium':
        return equilibrium.solve(model).state
    return model.initial_state()


def rhs_cost(model: MooringModel, y: np.ndarray, batch_time: float = 0.3) -> float:
    """Return the wall time of one rhs evaluation (s): best of three timed batches."""
    model.rhs(0.0, y)
    calls = 1
    while True:
        start = time.perf_counter()
        for _ in range(calls):
            model.rhs(0.0, y)
        elapsed = time.perf_counter() - start
        if elapsed > batch_time:
            break
        calls *= 4
    best = elapsed / calls
    for _ in range(2):
        start = time.perf_counter()
        for _ in range(calls):
            model.rhs(0.0, y)
        best = min(best, (time.perf_counter() - start) / calls)
    return best


class Deadline(Exception):
    """A run passed its wall-time limit."""


class GuardedModel:
    """
    The model with an rhs that raises :class:`Deadline` after a wall-clock time.

    Everything else is the wrapped model's, so a Stepper made from it runs the model
    itself; a step that never ends (a dense Jacobian of thousands of states) is cut off.
    """

    def __init__(self, model: MooringModel, deadline: float) -> None:
        self._model = model
        self._deadline = deadline

    def __getattr__(self, name):
        return getattr(self._model, name)

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """Return the model's rhs, or raise Deadline once perf_counter passes the deadline."""
        if time.perf_counter() > self._deadline:
            raise Deadline
        return self._model.rhs(t, y)


def timed_run(model: MooringModel, y0: np.ndarray, method: str, seconds: float, tick: float,
              limit: float) -> dict:
    """
    Advance a Stepper by ``tick`` (s) up to ``seconds`` (s) simulated; time every tick.

    Stops once ``limit`` wall seconds have passed (``finished`` is then False).  Returns
    the wall time (s), the simulated time reached (s), the tick wall times (s), steps and
    rhs evaluations.
    """
    start = time.perf_counter()
    stepper = integrate.Stepper(GuardedModel(model, start + limit), y0, method=method)
    ticks = []
    n_ticks = int(round(seconds / tick))
    finished = True
    try:
        with np.errstate(over='ignore', invalid='ignore'):
            for k in range(1, n_ticks + 1):
                stepper.advance_to(k * tick)
                ticks.append(stepper.last_wall_time)
    except Deadline:
        finished = False
    return {'wall': time.perf_counter() - start, 'reached': stepper.t, 'ticks': ticks,
            'steps': stepper.n_steps, 'nfev': stepper.nfev, 'finished': finished}


def bench_method(model: MooringModel, y0: np.ndarray, method: str, args) -> dict:
    """Return the best of ``args.repeats`` runs and the pooled ticks, or why it was skipped."""
    runs = []
    for _ in range(args.repeats):
        try:
            run = timed_run(model, y0, method, args.seconds, args.tick, args.limit)
        except RuntimeError as error:
            return {'skipped': f'failed: {error}'}
        if not run['finished']:
            return {'skipped': f'skipped: {run["reached"]:g} s simulated in the first '
                               f'{args.limit:g} s wall ({run["reached"] / run["wall"]:.3g} '
                               f'sim s/wall s)'}
        runs.append(run)
    best = min(runs, key=lambda run: run['wall'])
    ticks = np.concatenate([run['ticks'] for run in runs])
    return {'rate': args.seconds / best['wall'], 'wall': best['wall'], 'steps': best['steps'],
            'nfev': best['nfev'], 'median': np.median(ticks),
            'p10': np.percentile(ticks, 10), 'p90': np.percentile(ticks, 90),
            'max': ticks.max()}


def parse_args(argv=None) -> argparse.Namespace:
    """Return the command-line options."""
    parser = argparse.ArgumentParser(
        description='Simulated seconds per wall second, rhs cost and node tick cost of the '
                    'buoy-mooring model, for the §11 case and 8 lines of 100 masses.')
    parser.add_argument('--cases', nargs='+', choices=CASES, default=list(CASES),
                        help='cases to run (default: all)')
    parser.add_argument('--methods', nargs='+', default=None,
                        help=f'integrator methods (default: all the schema accepts, now '
                             f'{" ".join(allowed_methods())})')
    parser.add_argument('--seconds', type=float, default=2.0,
                        help='simulated seconds per run (default 2)')
    parser.add_argument('--repeats', type=int, default=3,
                        help='runs per method; the fastest counts (default 3)')
    parser.add_argument('--tick', type=float, default=0.02,
                        help='simulated time per Stepper.advance_to, s (default 0.02, 50 Hz)')
    parser.add_argument('--limit', type=float, default=60.0,
                        help='wall seconds after which a method is skipped (default 60)')
    return parser.parse_args(argv)


def main(argv=None) -> None:
    """Run the benchmark and print the tables."""
    args = parse_args(argv)
    methods = args.methods or allowed_methods()
    load = ', '.join(f'{value:.2f}' for value in os.getloadavg())
    print(f'numpy {np.__version__}, scipy {scipy.__version__}, {os.cpu_count()} CPUs, '
          f'load average {load}')
    print(f'runs: {args.seconds:g} s simulated from the initial state, best of '
          f'{args.repeats}; ticks of {args.tick:g} s; skip after {args.limit:g} s wall')
    models = {}
    print()
    print(f'{"case":<12} {"lines":>5} {"masses":>6} {"states":>6} {"rhs us":>9} '
          f'{"us/mass":>8}')
    for case in args.cases:
        model = build(case)
        y0 = start_state(model)
        models[case] = (model, y0)
        cost = rhs_cost(model, y0)
        print(f'{case:<12} {len(model.config.lines):>5} {model.n_masses:>6} {model.size:>6} '
              f'{cost * 1e6:>9.1f} {cost * 1e6 / model.n_masses:>8.2f}', flush=True)
    print()
    print(f'{"case":<12} {"method":<7} {"sim s/wall s":>12} {"steps":>7} {"nfev":>8} '
          f'{"tick median ms":>14} {"p10-p90 ms":>15} {"max ms":>8}')
    for case in args.cases:
        model, y0 = models[case]
        for method in methods:
            result = bench_method(model, y0, method, args)
            if 'skipped' in result:
                print(f'{case:<12} {method:<7} {result["skipped"]}', flush=True)
                continue
            spread = f'{result["p10"] * 1e3:.2f}-{result["p90"] * 1e3:.2f}'
            print(f'{case:<12} {method:<7} {result["rate"]:>12.3f} {result["steps"]:>7} '
                  f'{result["nfev"]:>8} {result["median"] * 1e3:>14.2f} {spread:>15} '
                  f'{result["max"] * 1e3:>8.1f}', flush=True)


if __name__ == '__main__':
    main()
