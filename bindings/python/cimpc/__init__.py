"""cimpc: contact-implicit model predictive control for legged robots.

The dynamics, the trajectory optimizer (IDTO), the walker in closed loop and the experiment
runner of the C++ toolkit, with NumPy arrays in and out. Names and argument order follow the
C++ API (and so Pinocchio's)::

    import numpy as np, cimpc
    model = cimpc.load_urdf(cimpc.ACHILLES_URDF)          # floating base
    data = cimpc.Data(model)
    q = cimpc.neutral(model)
    tau = cimpc.rnea(model, data, q, np.zeros(model.nv), np.zeros(model.nv))

Errors arrive as cimpc.Error subclasses (DimensionError, ParseError, ConfigError, YamlError,
NumericalError, SimulationError, IoError, LogicError) with the C++ messages. See docs/python.md.
"""

import os as _os

from ._cimpc import *  # noqa: F401,F403  (the C++ module's names are the API)
from ._cimpc import __version__, _run_experiments, _walk

#: Folder of the model data shipped with the module (the Achilles humanoid).
DATA_DIR = _os.path.join(_os.path.dirname(_os.path.abspath(__file__)), "data")
#: The Achilles humanoid: its description (legs, arms, contact spheres), URDF and settings.
ACHILLES_DIR = _os.path.join(DATA_DIR, "achilles")
ACHILLES_URDF = _os.path.join(ACHILLES_DIR, "achilles.urdf")
ACHILLES_DESCRIPTION = _os.path.join(ACHILLES_DIR, "achilles.yaml")
#: cimpc's walker settings (every key, the defaults) and the paper's values as an overlay.
WALKER_SETTINGS = _os.path.join(ACHILLES_DIR, "walker.yaml")
PAPER_SETTINGS = _os.path.join(ACHILLES_DIR, "paper.yaml")

SCENARIOS = ("stand", "walk", "backward", "stroll", "turn", "push", "terrain", "wall", "heights")
CONTROLLERS = ("proposed", "mpc", "hlip")
EXPERIMENTS = ("velocity_tracking", "random_push", "push_schedule", "push_phase_sweep", "uncertainty",
               "scenarios")


def _paths(value, name):
    if value is None:
        return []
    if isinstance(value, (str, _os.PathLike)):
        return [_os.fspath(value)]
    try:
        return [_os.fspath(v) for v in value]
    except TypeError:
        raise ConfigError(f"{name}: expected a path or a list of paths, got {type(value).__name__}") from None


def walk(scenario="walk", controller="proposed", *, configs=None, robot=None, urdf=None, duration=None,
         seed=0, push_time=None, simulator=None):
    """Run a walking scenario in closed loop, as ``achilles_walk`` does.

    scenario: one of SCENARIOS; controller: 'proposed' (HLIP + CI-MPC), 'mpc' (CI-MPC only) or
    'hlip' (HLIP only); configs: walker settings YAML files, each an overlay on the previous
    (default: WALKER_SETTINGS); robot: a biped description YAML (default: Achilles); urdf: the
    model (default: the description's); duration [s] in (0, 3600] (default: the scenario's);
    seed: the scenario's random draws; push_time [s]: the push start (push and wall);
    simulator: 'builtin' or 'mujoco' (default: the settings').

    Returns a WalkResult: .summary (dict, as summary.json), .log (dict of arrays), .log_table and
    .log_columns (log.csv), .replans, .to_dataframe() with pandas. Releases the GIL, so threads
    run walks in parallel.
    """
    configs = _paths(configs, "configs") or [WALKER_SETTINGS]
    robot = _os.fspath(robot) if robot is not None else ACHILLES_DESCRIPTION
    return _walk(scenario, controller, robot, _os.fspath(urdf) if urdf is not None else "", configs, duration,
                 seed, push_time, simulator)


def run_experiment(experiment="all", out="experiments_out", *, controllers=None, trials=None, quick=False,
                   configs=None, robot=None, urdf=None, jobs=1, seed_set="report", noise_reach="reference",
                   simulator=None, resume=False, quiet=True):
    """Run experiments of the experiment runner, as ``cimpc-experiments`` does (docs/experiments.md).

    experiment: a name of EXPERIMENTS, a list of them, or 'all'; out: the output folder (per
    experiment trials.jsonl, summary.json, table.md, table.csv, series/); controllers: a subset
    of CONTROLLERS (default: each experiment's); trials per row and controller (default: each
    experiment's; quick=True a handful); jobs: trials run at once (threads); seed_set: 'report'
    (the docs' draws) or 'tuning' (independent draws); noise_reach: 'reference' or 'controller'.

    Returns {experiment name: its summary.json as a dict}. Releases the GIL.
    """
    experiments = [experiment] if isinstance(experiment, str) else list(experiment)
    configs = _paths(configs, "configs") or [WALKER_SETTINGS]
    robot = _os.fspath(robot) if robot is not None else ACHILLES_DESCRIPTION
    controllers = [] if controllers is None else ([controllers] if isinstance(controllers, str) else list(controllers))
    return _run_experiments(experiments, _os.fspath(out), controllers, trials, quick, configs, robot,
                            _os.fspath(urdf) if urdf is not None else "", jobs, seed_set, noise_reach, simulator,
                            resume, quiet)


def _to_dataframe(self):
    """The log as a pandas DataFrame with log.csv's columns (needs pandas)."""
    import pandas  # optional: only this method needs it

    return pandas.DataFrame(self.log_table, columns=self.log_columns)


WalkResult.to_dataframe = _to_dataframe  # noqa: F405
