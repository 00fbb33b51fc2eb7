"""Train-track-bridge models behind one small interface, chosen by ``simulation.model``.

A model is a subpackage of this one whose ``MODEL`` is an instance of
:class:`TrainTrackModel` (in the way a backend of xarray is a ``BackendEntrypoint``):
its class attributes are the model's data contract (``responses``, ``irregularities``,
``contact_laws``, ``uses_contact_table``), its methods the model's life cycle
(``check_config``, ``build``, ``simulate``, ``static_response``, ``modes``).
:func:`get` returns the ``MODEL`` of a name of :data:`MODEL_NAMES`; :func:`build` builds
the configured one. A new model is a new subpackage with its ``MODEL`` and a name in
:data:`MODEL_NAMES` (and the schema's ``simulation.model`` enum).
"""

from __future__ import annotations

import abc
import importlib
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from .. import layout

if TYPE_CHECKING:
    import xarray as xr

    from ..modes import Modes

__all__ = ["MODEL_NAMES", "INDEX_DIMS", "Response", "RunModel", "SimulationDiverged",
           "TrainTrackModel", "get", "responses", "all_response_variables", "collect", "build",
           "uniform_grid", "front_positions", "simulation_settings", "active_rows",
           "rest_behind", "solve_rows", "DT_MAX", "REST_AHEAD", "SOLVERS"]

#: Names of the models (modules of this package), the allowed ``simulation.model``.
MODEL_NAMES: tuple[str, ...] = ("planar", "spatial")

#: Dimensions that select one series of a response, in selection order.
INDEX_DIMS: tuple[str, ...] = ("span", "vehicle", "wheelset", "side")

#: Largest ``simulation.dt``, s (the schema's maximum): the default, whose peaks of the
#: wheel/rail force and deck acceleration on rough track are up to 3.9 % and 7 % off the
#: converged ones (the schema's description gives the convergence study).
DT_MAX = 1.0e-3


#: Distance ahead of the leading wheelset beyond which the track is held at rest, m
#: (:func:`active_rows`). The rail's static deflection bowl on its supports decays as
#: ``exp(-x / L)`` with ``L = (4 EI / k)^(1/4)``, about 1 m on the default slab track,
#: and at train speeds far below the track's critical speed little propagates ahead of
#: it. Measured against the whole track solved in every step (contact tolerance
#: 1e-11), the largest change of a response, of its peak (the wheel unloading ratio;
#: the wheel forces an order less, the deck's three): on ``config/spatial-ci.yaml``
#: 3e-4 at 10 m, 2e-6 at 20 m, 5e-7 at 30 m, 5e-8 at 45 m; one tractor on 2 mm waves
#: of lateral and vertical irregularity, 60 m before the bridge, 1e-5 at 30 m and 3e-10
#: at 45 m (``tests/test_spatial.py``).
REST_AHEAD = 45.0

#: ``simulation.solver``: ``exact`` solves every row of the track and bridge that can
#: move (the planar model all of them, the spatial model all but those more than
#: :data:`REST_AHEAD` ahead of the train, :func:`active_rows`); ``fast`` holds the track
#: more than ``simulation.window_behind`` behind the train (:func:`rest_behind`) and
#: ``simulation.window_ahead`` ahead of it at rest, in both models (:func:`solve_rows`).
SOLVERS: tuple[str, ...] = ("exact", "fast")


class SimulationDiverged(RuntimeError):
    """The contact iteration did not converge, or the state became non-finite."""


@dataclass(frozen=True)
class Response:
    """A response variable of ``samples/*.nc``.

    Attributes
    ----------
    dims : tuple of str
        Dimensions after ``(point, time)``, each one of :data:`INDEX_DIMS`.
    units : str
        UDUNITS string.
    long_name : str
        CF long name, with the sign convention.
    """

    dims: tuple[str, ...]
    units: str
    long_name: str


@dataclass(frozen=True)
class RunModel:
    """What every model's run has: time stepping, the train's layout and the contact
    iteration's settings (a model's ``Model`` extends it with its matrices).

    Attributes
    ----------
    dt : float
        Newmark time step, s.
    n_steps, output_every : int
    speed : float
        m/s.
    x_start : float
        Track position of the leading wheelset at ``t = 0``, m.
    offsets : ndarray, shape (n_wheelsets,)
        Distance of each wheelset behind the leading one, m.
    n_vehicles : int
    gravity : float
        m s-2.
    contact_tolerance : float
        Of the contact iteration, relative to the largest static wheelset load.
    max_iterations : int
    """

    #: The model that built it (:func:`get`), set by each model's subclass.
    model_name: ClassVar[str] = ""

    dt: float
    n_steps: int
    output_every: int
    speed: float
    x_start: float
    offsets: np.ndarray
    n_vehicles: int
    gravity: float
    contact_tolerance: float
    max_iterations: int

    def wheelset_positions(self, time: np.ndarray | float) -> np.ndarray:
        """Track positions (m) of every wheelset at ``time`` (s), shape (..., n_wheelsets)."""
        t = np.asarray(time, dtype=float)[..., None]
        return self.x_start + self.speed * t - self.offsets


class TrainTrackModel(abc.ABC):
    """One train-track-bridge model: its data contract and its life cycle.

    Attributes
    ----------
    name : str
        The ``simulation.model`` that selects it (one of :data:`MODEL_NAMES`).
    responses : dict of str to Response
        The time histories one run produces, by variable name, in output order: the data
        contract of ``samples/*.nc``. The schema's response variables, the config checks,
        the batch writer, the response selectors and the model's own output allocation
        all read this one list.
    irregularities : tuple of str
        The rail irregularity variables of ``irregularities.nc`` that a run reads (one the
        file lacks, because its component is not configured, is zero).
    contact_laws : tuple of str
        The allowed ``simulation.contact`` (normal contact laws).
    uses_contact_table : bool
        Whether :meth:`build` reads the contact table (``contact_table.nc``).
    group_size : int
        How many samples :meth:`simulate_samples` runs together (the batch hands it
        groups of this size).
    """

    name: ClassVar[str]
    responses: ClassVar[Mapping[str, Response]]
    irregularities: ClassVar[tuple[str, ...]]
    contact_laws: ClassVar[tuple[str, ...]] = ("hertz",)
    uses_contact_table: ClassVar[bool] = False
    group_size: ClassVar[int] = 1

    @abc.abstractmethod
    def check_config(self, config: Mapping[str, Any]) -> list[str]:
        """Every constraint on the model's parameters that the JSON schema cannot express,
        as messages naming the config key and what is allowed (empty: valid);
        ``ttbpdem validate`` and a Snakemake run both call it
        (:func:`ttbpdem.config.validate_config`)."""

    @abc.abstractmethod
    def build(self, config: Mapping[str, Any], contact_table: xr.Dataset | None = None
              ) -> RunModel:
        """Everything of a run that does not depend on the sample (picklable: Dask sends it
        to every worker once). ``contact_table`` (``contact_table.nc``) is read by a model
        that uses one, computed from the config where None; ignored otherwise."""

    @abc.abstractmethod
    def simulate(self, model: RunModel, x: np.ndarray | None,
                 rails: Mapping[str, np.ndarray] | None) -> dict[str, np.ndarray]:
        """One run: ``x`` the uniform track grid (m) and ``rails`` a mapping of the
        ``irregularities`` arrays on it (both None for a smooth track). Returns ``time``
        (s), every variable of ``responses`` with dims (time, ...) and the model's
        diagnostics (``wheel_lift``: output steps with a wheel off the rail per wheel;
        ``contact_iterations`` per time step)."""

    def simulate_samples(self, model: RunModel, x: np.ndarray | None,
                         rails: Sequence[Mapping[str, np.ndarray] | None]
                         ) -> list[dict[str, np.ndarray] | Exception]:
        """Several runs on one grid ``x``, one per mapping of ``rails``: each run's
        :meth:`simulate` result, or the error it failed with (the others run on). Here
        one after the other; a model that runs samples together overrides it."""
        out: list[dict[str, np.ndarray] | Exception] = []
        for r in rails:
            try:
                out.append(self.simulate(model, x, r))
            except Exception as err:  # noqa: BLE001 - a failure is the sample's own
                out.append(err)
        return out

    @abc.abstractmethod
    def static_response(self, model: RunModel, front_positions: np.ndarray
                        ) -> dict[str, np.ndarray]:
        """The static response under the train's weight with its leading wheelset at each
        of ``front_positions`` (m): ``bridge_midspan_deflection`` (m, positive down)
        with dims (position, span)."""

    def modes(self, model: RunModel, n_modes: int) -> Modes:
        """The ``n_modes`` lowest modes of the built model's track and bridge, each named
        by where its kinetic energy lies (:func:`ttbpdem.modes.model_modes`)."""
        from ..modes import model_modes

        return model_modes(model, n_modes)


def get(name: str) -> TrainTrackModel:
    """The model ``name`` (one of :data:`MODEL_NAMES`)."""
    if name not in MODEL_NAMES:
        raise ValueError(f"simulation.model must be one of {list(MODEL_NAMES)}, got {name!r}")
    return importlib.import_module(f"{__name__}.{name}").MODEL


def build(config: Mapping[str, Any], contact_table: xr.Dataset | None = None) -> RunModel:
    """The model of ``simulation.model`` built from ``config`` (and the contact table for a
    model that uses one, computed from the config if None)."""
    return get(config["simulation"]["model"]).build(config, contact_table)


def responses(name: str) -> dict[str, Response]:
    """The response variables of model ``name``."""
    return dict(get(name).responses)


def all_response_variables() -> list[str]:
    """Every response variable of any model, sorted (the schema's enum)."""
    return sorted({v for name in MODEL_NAMES for v in responses(name)})


def simulation_settings(config: Mapping[str, Any]) -> dict[str, Any]:
    """The ``simulation`` settings every model reads, checked: ``dt`` (s), ``n_steps``
    (time steps of the run), ``every`` (output steps), ``tol`` (contact tolerance),
    ``iters``, ``gravity`` (m s-2), ``contact`` (the normal contact law: one of the
    model's ``contact_laws``), ``solver`` (one of :data:`SOLVERS`), ``behind`` and
    ``ahead`` (m, ``simulation.window_behind`` and ``window_ahead``)."""
    sim = config["simulation"]
    dt = float(sim["dt"])
    if not 0 < dt <= DT_MAX:
        raise ValueError(f"simulation.dt must lie in (0, {DT_MAX}] s, got {dt}")
    if not float(config["train"]["speed_kmh"]) > 0:
        raise ValueError(f"train.speed_kmh must be > 0, got {config['train']['speed_kmh']}")
    n_steps = int(np.ceil(layout.duration(config) / dt - 1e-9))
    every = int(sim["output_every"])
    if not 1 <= every <= n_steps or every != sim["output_every"]:
        raise ValueError(f"simulation.output_every must be an integer in [1, {n_steps}] (the "
                         f"run's time steps of simulation.dt), got {sim['output_every']}")
    tol = float(sim["contact_tolerance"])
    if not 0 < tol < 1:
        raise ValueError(f"simulation.contact_tolerance must lie in (0, 1), got {tol}")
    iters = int(sim["max_iterations"])
    if iters < 1:
        raise ValueError(f"simulation.max_iterations must be >= 1, got {sim['max_iterations']}")
    gravity = float(sim["gravity"])
    if not gravity >= 0:
        raise ValueError(f"simulation.gravity must be >= 0 (m s-2), got {gravity}")
    contact = sim.get("contact", "hertz")
    laws = get(sim["model"]).contact_laws
    if contact not in laws:
        raise ValueError(f"simulation.contact must be one of {list(laws)} for simulation.model "
                         f"{sim['model']!r}, got {contact!r}")
    solver = sim.get("solver", "exact")
    if solver not in SOLVERS:
        raise ValueError(f"simulation.solver must be one of {list(SOLVERS)}, got {solver!r}")
    window = {}
    for key, default in (("behind", 20.0), ("ahead", 20.0)):
        window[key] = float(sim.get(f"window_{key}", default))
        if not window[key] > 0:
            raise ValueError(f"simulation.window_{key} must be > 0 (m), got {window[key]}")
    return {"dt": dt, "n_steps": n_steps, "every": every, "tol": tol, "iters": iters,
            "gravity": gravity, "contact": contact, "solver": solver, **window}


def uniform_grid(x: np.ndarray, lo: float, hi: float) -> tuple[float, float]:
    """Start and step (m) of ``x``, a uniform increasing grid of track positions that
    must cover the wheelset positions ``[lo, hi]`` of a run; ValueError otherwise."""
    dx = (x[-1] - x[0]) / (x.size - 1)
    if not dx > 0 or np.max(np.abs(np.diff(x) - dx)) > 1e-6 * dx:
        raise ValueError("x must be a uniform, increasing grid")
    if x[0] > lo + 1e-9 or x[-1] < hi - 1e-9:
        raise ValueError(f"x must cover the wheelset positions [{lo:.3f}, {hi:.3f}] m, "
                         f"got [{x[0]:.3f}, {x[-1]:.3f}]")
    return float(x[0]), float(dx)


def front_positions(front: Any, offsets: np.ndarray, rail_start: float,
                    rail_end: float) -> np.ndarray:
    """Leading-wheelset positions (m) of a static response as a 1-D array, checked to be
    finite and to keep every wheelset (``offsets`` behind it) on the rail."""
    out = np.atleast_1d(np.asarray(front, dtype=float))
    if out.ndim != 1 or out.size == 0 or not np.all(np.isfinite(out)):
        raise ValueError("front_positions must be a non-empty 1-D array of finite positions")
    lo, hi = float(out.min() - offsets.max()), float(out.max() - offsets.min())
    if lo < rail_start - 1e-9 or hi > rail_end + 1e-9:
        raise ValueError(f"the wheelsets must stay on the rail [{rail_start:.3f}, "
                         f"{rail_end:.3f}] m; these positions span [{lo:.3f}, {hi:.3f}] m")
    return out


def collect(checks: Iterable[Callable[[], object]]) -> list[str]:
    """Run parameter builders, returning their ``ValueError`` messages (each names its
    config key and what is allowed) instead of raising: a model's ``check_config``."""
    problems = []
    for func in checks:
        try:
            func()
        except ValueError as err:
            problems.append(f"config: {err}")
    return problems


def active_rows(dof_position: np.ndarray, front: np.ndarray, bridge_length: float,
                ahead: float = REST_AHEAD) -> np.ndarray:
    """Number of leading DOFs a step solves for: those the train can have set moving.

    The structure's DOFs are numbered by track position, so the DOFs ahead of the
    train, still at rest, are the trailing ones; holding them at zero leaves the
    leading block of the system, whose Cholesky factor is the leading block of the
    whole one (:func:`ttbpdem.linalg.forward_solve`): the step's solves stop at its
    end. A row enters when the leading wheelset comes within ``ahead`` of its position;
    the bridge enters as a whole (a girder deflects along its span under a load on it),
    when the leading wheelset comes within ``ahead`` of its start.

    Parameters
    ----------
    dof_position : ndarray, shape (n_dofs,)
        Track position of each DOF, m, non-decreasing.
    front : ndarray, shape (n_steps + 1,)
        Position of the leading wheelset in each step, m, non-decreasing.
    bridge_length : float
        The bridge spans ``[0, bridge_length]``, m.
    ahead : float
        m.

    Returns
    -------
    ndarray of int64, shape (n_steps + 1,)
        Non-decreasing, at most ``n_dofs``.
    """
    reach = np.asarray(front, dtype=float) + ahead
    reach = np.where(reach >= 0.0, np.maximum(reach, bridge_length + ahead), reach)
    end = np.searchsorted(np.asarray(dof_position, dtype=float), reach, side="right")
    return np.maximum.accumulate(end).astype(np.int64)


def rest_behind(dof_position: np.ndarray, rear: np.ndarray, behind: float) -> np.ndarray:
    """Number of leading DOFs the fast solver holds at rest in each step: the track
    that the train has left ``behind`` metres behind it, before the bridge.

    The DOFs are numbered by track position, so these are the leading ones. Behind the
    train the rail's deflection bowl decays as ``exp(-x / L)``, ``L`` about 1 m, and its
    free vibration is damped by the supports; the bridge (from position 0 on) and the
    track within ``behind`` of its start are never held. Holding the leading rows at
    rest sets their right-hand side to zero (their forward substitution is then zero,
    :func:`ttbpdem.linalg.forward_solve`) and leaves them out of the back substitution:
    the rest is solved as though the track behind were unloaded and at rest, an error
    that falls with ``behind`` (``tests/test_fast_solver.py``).

    Parameters
    ----------
    dof_position : ndarray, shape (n_dofs,)
        Track position of each DOF, m, non-decreasing.
    rear : ndarray, shape (n_steps + 1,)
        Position of the rear wheelset in each step, m, non-decreasing.
    behind : float
        m, ``simulation.window_behind``.

    Returns
    -------
    ndarray of int64, shape (n_steps + 1,)
        Non-decreasing.
    """
    reach = np.minimum(np.asarray(rear, dtype=float), 0.0) - behind
    start = np.searchsorted(np.asarray(dof_position, dtype=float), reach, side="left")
    return np.maximum.accumulate(start).astype(np.int64)


def solve_rows(dof_position: np.ndarray, run: Mapping[str, Any], bridge_length: float,
               sim: Mapping[str, Any], hold_ahead: bool) -> tuple[np.ndarray, np.ndarray]:
    """The rows ``start, end`` (each (n_steps + 1,), int64) a step solves for: those
    from ``start`` on and below ``end``, the rest held at rest.

    ``run`` holds :func:`ttbpdem.models.common.run_settings`' ``x_start``, ``speed``,
    ``dt``, ``n_steps`` and ``offsets``; ``sim`` :func:`simulation_settings`' ``solver``
    (:data:`SOLVERS`), ``behind`` and ``ahead``. ``exact`` holds the track more than
    :data:`REST_AHEAD` ahead (:func:`active_rows`) where ``hold_ahead``, nothing behind;
    ``fast`` the track ``ahead`` ahead and ``behind`` behind (:func:`rest_behind`).
    """
    front = run["x_start"] + run["speed"] * run["dt"] * np.arange(run["n_steps"] + 1)
    fast = sim["solver"] == "fast"
    n = np.asarray(dof_position).size
    behind = sim["behind"]
    if fast:
        end = active_rows(dof_position, front, bridge_length, sim["ahead"])
    elif hold_ahead:
        end = active_rows(dof_position, front, bridge_length)
    else:
        end = np.full(front.size, n, dtype=np.int64)
    start = (rest_behind(dof_position, front - np.max(run["offsets"]), behind) if fast
             else np.zeros(front.size, dtype=np.int64))
    return start, end
