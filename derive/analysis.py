"""Numeric analysis of one aircraft: A and B, dimensional derivatives, modes, transfer functions.

:func:`analyze` takes an :class:`~derive.data.Aircraft` (one steady flight condition) and
returns an :class:`Analysis` with, for the longitudinal (``u alpha q theta``; input
``delta_e``) and lateral (``beta p r phi``; inputs ``delta_a delta_r``) models:

* the numeric solved-form matrices ``A`` and ``B`` in the aircraft file's units;
* the dimensional stability parameters of Tables 7.1 and 7.2 (``X_u``, ``Z_alpha``, ``M_q``,
  ``Y_beta``, ``L_p`` …) evaluated from :func:`derive.linearize.dimensional_derivatives`, and
  for the lateral model the *primed* parameters (``L_beta_p``, ``N_r_p`` …, the ``Ixz``
  coupling solved, see below);
* the flight modes (:mod:`derive.modes`) with the literal approximations beside them and the
  relative errors;
* the transfer function of every input → state pair (numeric coefficients).

``Analysis.to_json_dict()`` is the fixed JSON schema of ``derive analyze --json``
(``docs/analysis.md``).

Evaluators
----------
The numeric ``A`` and ``B`` come from the generated NumPy evaluators ``generated.longitudinal``
and ``generated.lateral`` when they can be imported: each exposes ``PARAMETERS`` (a tuple of
names) and ``state_matrices(p) -> (A, B)`` with ``p`` the 1-D float array in
``PARAMETERS`` order, filled by :func:`parameter_vector`. When a module is absent, or asks
for a parameter that the aircraft does not provide, or returns matrices of the wrong shape,
the symbolic models of :func:`derive.linearize.linearize` are lambdified once per process and
used instead. Each model's ``ModelAnalysis.evaluator`` (an :class:`Evaluator`) records which
one was used and why.

Primed lateral parameters
-------------------------
The roll and yaw rows of the lateral model are ``ṗ − (Ixz/Ixx) ṙ = L`` and
``ṙ − (Ixz/Izz) ṗ = N`` (stability-axis inertias, ``Ixz = ∫ x z dm``, per unit inertia), so
with ``D = 1 − Ixz²/(Ixx Izz)``

.. math::

    L'_x = \\frac{L_x + (I_{xz}/I_{xx}) N_x}{D}, \\qquad
    N'_x = \\frac{N_x + (I_{xz}/I_{zz}) L_x}{D}

for every ``x`` in ``beta Tbeta betadot p r da dr``. Without ``β̇`` derivatives these are the
entries of the solved lateral ``A`` and ``B`` (``tests/test_analysis.py`` checks this against
the engine's solved matrices).

Transfer functions
------------------
For ``x' = A x + B u`` and the output ``y = x_i``, the transfer function to input ``u_j`` is
``N(s)/Δ(s)`` with ``Δ(s) = det(sI − A) = s^n + a_1 s^{n−1} + … + a_n`` and

.. math::

    N(s) = \\sum_{k=0}^{n-1} s^{n-1-k} \\sum_{l=0}^{k} a_l\\, e_i^T A^{k-l} b_j ,
    \\qquad a_0 = 1,

which follows from ``adj(sI − A) = Σ_k s^{n−1−k} Σ_{l≤k} a_l A^{k−l}`` (the Faddeev–LeVerrier
recursion). A coefficient smaller than ``1e-12`` of the sum of the magnitudes of its terms is
cancellation noise and is set to zero, so structural zeros (``e_iᵀ A^k b_j = 0``, the zero
at ``s = 0`` of ``q/delta_e``) are exact and relative degrees are right; leading zeros are
dropped.
"""

from __future__ import annotations

import functools
import importlib
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from derive.data import Aircraft, Inertia
from derive.modes import (
    LATERAL_STATES,
    LONGITUDINAL_STATES,
    Approximation,
    Comparison,
    Mode,
    approximations,
    compare_with_approximations,
    lateral_modes,
    longitudinal_modes,
)
from derive.units import UNIT_LABELS

__all__ = [
    "LATERAL_INPUTS",
    "LATERAL_STATES",
    "LONGITUDINAL_INPUTS",
    "LONGITUDINAL_STATES",
    "PRIMED_BASES",
    "Analysis",
    "Evaluator",
    "ModelAnalysis",
    "NumericTransferFunction",
    "UnknownParameterError",
    "analyze",
    "dimensional_derivative_values",
    "parameter_vector",
    "primed_derivatives",
    "state_matrices",
    "transfer_functions",
]

#: Inputs reported for the longitudinal model (the symbolic model also carries ``thrust``).
LONGITUDINAL_INPUTS = ("delta_e",)
LATERAL_INPUTS = ("delta_a", "delta_r")
#: Lateral derivatives that get a primed form ``L_<x>_p``, ``N_<x>_p``.
PRIMED_BASES = ("beta", "Tbeta", "betadot", "p", "r", "da", "dr")

_STATES = {"longitudinal": LONGITUDINAL_STATES, "lateral": LATERAL_STATES}
_INPUTS = {"longitudinal": LONGITUDINAL_INPUTS, "lateral": LATERAL_INPUTS}
# Inputs of the symbolic models of derive.linearize (the column order of their B).
_SYMBOLIC_INPUTS = {"longitudinal": ("delta_e", "thrust"), "lateral": ("delta_a", "delta_r")}
_LONGITUDINAL_PREFIX = ("X_", "Z_", "M_")
_LATERAL_PREFIX = ("Y_", "L_", "N_")


class UnknownParameterError(KeyError):
    """A parameter name that the aircraft data cannot supply."""

    def __str__(self) -> str:  # KeyError would print the repr of the message
        return str(self.args[0]) if self.args else ""


# --------------------------------------------------------------------------------------------
# parameters
# --------------------------------------------------------------------------------------------
def parameter_vector(aircraft: Aircraft | Mapping[str, float], model, *,
                     axes: str | None = None) -> np.ndarray:
    """The 1-D float array of parameter values in a model's ``PARAMETERS`` order.

    This is the bridge between aircraft data and generated evaluators, whose functions take
    ``p`` in their ``PARAMETERS`` order. Names are those of
    :meth:`derive.data.Aircraft.parameters`: every coefficient key plus
    ``m g Ixx Iyy Izz Ixz S b cbar rho V alpha gamma``. The inertias depend on the axes:
    the linear models take them in stability axes, ``generated.rigid_body`` in body axes.
    Each generated module says which in ``INERTIA_AXES``, so pass the module itself.

    Parameters
    ----------
    aircraft : Aircraft or mapping
        An aircraft, or a mapping name → value (used as it is, e.g.
        ``aircraft.parameters("body")``).
    model : module or sequence of str
        A generated module (``generated.rigid_body``, or one from
        :func:`derive.codegen.load_compiled`): its ``PARAMETERS`` and ``INERTIA_AXES``. Or
        the parameter names themselves.
    axes : {"stability", "body"}, optional
        Axes of the aircraft's inertias. Needed when ``aircraft`` is an Aircraft, the names
        include an inertia and ``model`` declares no ``INERTIA_AXES``; it must agree with
        ``INERTIA_AXES`` when both are given.

    Returns
    -------
    numpy.ndarray
        ``float64`` array of length ``len(PARAMETERS)``.

    Raises
    ------
    UnknownParameterError
        (a ``KeyError``) naming every parameter that cannot be supplied.
    ValueError
        When the inertia axes are unknown, missing or contradict the module's.

    Examples
    --------
    >>> import generated.rigid_body as rb
    >>> from derive.data import load_aircraft
    >>> ac = load_aircraft("nt33a_power_approach")
    >>> p = parameter_vector(ac, rb)                    # body-axis inertias, as rb declares
    >>> rb.INERTIA_AXES, bool(p[rb.PARAMETERS.index("Ixz")] == ac.inertia_body.Ixz)
    ('body', True)
    >>> parameter_vector(ac, ("V", "Cm_q", "S"))         # no inertia: no axes needed
    array([228.  , -10.  , 234.8])
    """
    if isinstance(model, str):
        raise TypeError(
            f"model = {model!r}: expected a generated module (generated.{model}) or a "
            "sequence of parameter names, not a string")
    if hasattr(model, "PARAMETERS"):
        names = tuple(model.PARAMETERS)
        declared = getattr(model, "INERTIA_AXES", None)
        what = getattr(model, "__name__", type(model).__name__)
    else:
        names, declared, what = tuple(model), None, "the names"
    if axes is not None and declared is not None and axes != declared:
        raise ValueError(
            f"axes = {axes!r} contradicts {what}.INERTIA_AXES = {declared!r}: the module's "
            f"inertias are in {declared} axes; drop axes= (or pass {declared!r})")
    if isinstance(aircraft, Aircraft):
        chosen = axes or declared
        if chosen is None:
            inertias = [n for n in names if n in Inertia._fields]
            if inertias:
                raise ValueError(
                    f"parameter_vector: {what} include the inertias {' '.join(inertias)} but "
                    "no axes are known; pass the generated module (it declares "
                    "INERTIA_AXES), or axes='stability' (linear models) or axes='body' "
                    "(generated.rigid_body)")
            chosen = "stability"
        values = aircraft.parameters(chosen)  # which rejects an unknown frame
    else:
        if axes is not None:
            raise ValueError(
                f"axes = {axes!r} applies to an Aircraft; a mapping's values are used as they "
                "are (build it with aircraft.parameters(axes))")
        values = aircraft
    missing = [n for n in names if n not in values]
    if missing:
        known = ", ".join(sorted(values)[:8]) + ", ..."
        raise UnknownParameterError(
            f"parameter(s) {', '.join(map(repr, missing))}: not in the aircraft parameters "
            f"(found {len(values)} names: {known}); expected coefficient keys or "
            "m g Ixx Iyy Izz Ixz S b cbar rho V alpha gamma; regenerate the evaluator or add "
            "the data to the aircraft file"
        )
    return np.array([float(values[n]) for n in names], dtype=float)


# --------------------------------------------------------------------------------------------
# evaluators of A and B
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Evaluator:
    """Which evaluator produced a model's numeric ``A`` and ``B``.

    ``kind`` is ``"generated"`` (module ``module``) or ``"symbolic"`` (lambdified
    :func:`derive.linearize.linearize` model); ``reason`` says why the generated module was
    not used; ``seconds`` is the evaluation time including any one-time setup.
    """

    kind: str
    module: str
    reason: str = ""
    seconds: float = 0.0

    def to_dict(self) -> dict:
        return {"kind": self.kind, "module": self.module, "reason": self.reason,
                "seconds": self.seconds}  # fmt: skip


@functools.cache
def _symbolic_evaluator(model: str):
    """``(names, f)`` with ``f(*values) -> (A, B)`` for a linearize() model, built once."""
    import sympy as sp

    from derive.linearize import linearize

    lm = getattr(linearize(), model)
    syms = lm.parameters
    f = sp.lambdify(syms, [lm.A_solved, lm.B_solved], modules="numpy", dummify=True,
                    cse=True)  # fmt: skip
    return tuple(s.name for s in syms), f


def _generated_module(model: str):
    """The generated module or a string saying why it cannot be used."""
    name = f"generated.{model}"
    try:
        mod = importlib.import_module(name)
    except ImportError as exc:
        return None, f"{name} not importable ({exc}); run 'derive generate'"
    for attr in ("PARAMETERS", "state_matrices"):
        if not hasattr(mod, attr):
            return None, f"{name} has no {attr}; regenerate it with 'derive generate'"
    states = tuple(getattr(mod, "STATES", _STATES[model]))
    if states != _STATES[model]:
        return None, f"{name}.STATES = {states}; expected {_STATES[model]}"
    return mod, ""


def state_matrices(aircraft: Aircraft, model: str, prefer_generated: bool = True):
    """Numeric solved-form ``A`` and ``B`` of one linear model at the aircraft's condition.

    Parameters
    ----------
    aircraft : Aircraft
    model : {"longitudinal", "lateral"}
    prefer_generated : bool
        Try ``generated.<model>`` first (see the module notes); ``False`` forces the
        symbolic fallback.

    Returns
    -------
    A : (4, 4) ndarray
    B : (4, m) ndarray
        Columns in the order of ``inputs``.
    inputs : tuple of str
        ``("delta_e", "thrust")`` or ``("delta_e",)`` (longitudinal, as the evaluator
        provides), ``("delta_a", "delta_r")`` (lateral).
    evaluator : Evaluator

    Examples
    --------
    >>> from derive.data import load_aircraft
    >>> A, B, inputs, ev = state_matrices(load_aircraft("nt33a_power_approach"), "lateral")
    >>> A.shape, inputs
    ((4, 4), ('delta_a', 'delta_r'))
    """
    if model not in _STATES:
        raise ValueError(f"model = {model!r}: unknown model; expected 'longitudinal' or "
                         "'lateral'")  # fmt: skip
    start = time.perf_counter()
    reason = "prefer_generated=False"
    if prefer_generated:
        mod, reason = _generated_module(model)
        if mod is not None:
            try:
                p = parameter_vector(aircraft, mod, axes="stability")
            except (UnknownParameterError, ValueError) as exc:
                reason = f"generated.{model}: {exc}"
            else:
                A, B = (np.asarray(M, dtype=float) for M in mod.state_matrices(p))
                inputs = tuple(getattr(mod, "INPUTS", ()))
                if not inputs:
                    inputs = _SYMBOLIC_INPUTS[model][: B.shape[1] if B.ndim == 2 else 1]
                B = B.reshape(4, -1) if B.ndim == 1 else B
                if A.shape == (4, 4) and B.shape == (4, len(inputs)) and all(
                        u in inputs for u in _INPUTS[model]):
                    ev = Evaluator("generated", mod.__name__, "", time.perf_counter() - start)
                    return A, B, inputs, ev
                reason = (f"generated.{model} returned A {A.shape}, B {B.shape} for inputs "
                          f"{inputs}; expected (4, 4) and B with columns {_INPUTS[model]}")
    names, f = _symbolic_evaluator(model)
    p = parameter_vector(aircraft, names, axes="stability")
    A, B = (np.asarray(M, dtype=float) for M in f(*p))
    ev = Evaluator("symbolic", f"derive.linearize.linearize().{model}", reason,
                   time.perf_counter() - start)  # fmt: skip
    return A, B, _SYMBOLIC_INPUTS[model], ev


# --------------------------------------------------------------------------------------------
# dimensional derivatives
# --------------------------------------------------------------------------------------------
@functools.cache
def _derivative_evaluator():
    """``(names, parameter names, f)`` of the symbolic dimensional derivatives, built once."""
    import sympy as sp

    from derive.linearize import dimensional_derivatives

    exprs = dimensional_derivatives()
    names = tuple(exprs)
    syms = sorted(set().union(*(sp.sympify(e).free_symbols for e in exprs.values())),
                  key=lambda s: s.name)  # fmt: skip
    f = sp.lambdify(syms, [sp.sympify(exprs[n]) for n in names], modules="numpy",
                    dummify=True)  # fmt: skip
    return names, tuple(s.name for s in syms), f


def primed_derivatives(d: Mapping[str, float], Ixx: float, Izz: float, Ixz: float
                       ) -> dict[str, float]:
    """Primed lateral parameters ``L_<x>_p``, ``N_<x>_p`` (the ``Ixz`` coupling solved).

    Parameters
    ----------
    d : mapping
        Unprimed ``L_<x>``, ``N_<x>`` (per unit stability-axis inertia); absent ones count
        as zero.
    Ixx, Izz, Ixz : float
        Stability-axis inertias, ``Ixz = ∫ x z dm``.

    Returns
    -------
    dict
        ``L_beta_p``, ``N_beta_p``, … for ``x`` in :data:`PRIMED_BASES` (module notes).

    Examples
    --------
    >>> out = primed_derivatives({"L_p": -1.0, "N_p": -0.1}, 1.0, 2.0, 0.5)
    >>> round(out["L_p_p"], 6), round(out["N_p_p"], 6)
    (-1.2, -0.4)
    """
    D = 1.0 - Ixz * Ixz / (Ixx * Izz)
    out = {}
    for x in PRIMED_BASES:
        L, N = float(d.get(f"L_{x}", 0.0)), float(d.get(f"N_{x}", 0.0))
        out[f"L_{x}_p"] = (L + Ixz / Ixx * N) / D
        out[f"N_{x}_p"] = (N + Ixz / Izz * L) / D
    return out


def _generated_derivatives(aircraft):
    """Values from ``generated.dimensional_derivatives``, or None when it cannot be used."""
    try:
        mod = importlib.import_module("generated.dimensional_derivatives")
        names = mod.SIGNATURES["dimensional_derivatives"]["names"]["d"]
        p = parameter_vector(aircraft, mod, axes="stability")
    except (ImportError, AttributeError, KeyError, TypeError, ValueError):
        return None
    values = np.ravel(mod.dimensional_derivatives(p))
    if values.shape != (len(names),):
        return None
    return {name: float(v) for name, v in zip(names, values, strict=True)}


def dimensional_derivative_values(aircraft: Aircraft, prefer_generated: bool = True
                                  ) -> dict[str, float]:
    """Dimensional stability parameters (Tables 7.1, 7.2) of the aircraft, with primed forms.

    The expressions are :func:`derive.linearize.dimensional_derivatives` (derived, in the
    nondimensional coefficients) evaluated with the stability-axis parameters; the primed
    lateral parameters are added by :func:`primed_derivatives`. Units: the file's (e.g.
    ``X_u`` in 1/s, ``Z_alpha`` in ft/s², ``M_q`` in 1/s).

    The derivation takes a few seconds of SymPy; when the generated module
    ``generated.dimensional_derivatives`` exists (``PARAMETERS``; a function
    ``dimensional_derivatives(p)`` returning one vector ``d`` whose entries are named in
    ``SIGNATURES["dimensional_derivatives"]["names"]["d"]``) and ``prefer_generated`` is
    true, it is evaluated instead.

    Examples
    --------
    >>> from derive.data import load_aircraft
    >>> d = dimensional_derivative_values(load_aircraft("nt33a_power_approach"))
    >>> round(d["M_q"], 3)   # CR-2144 Table II-3 prints M_q = -0.694
    -0.693
    """
    d = _generated_derivatives(aircraft) if prefer_generated else None
    if d is None:
        names, params, f = _derivative_evaluator()
        values = [float(v) for v in f(*parameter_vector(aircraft, params, axes="stability"))]
        d = dict(zip(names, values, strict=True))
    i = aircraft.inertia_stability
    d.update(primed_derivatives(d, i.Ixx, i.Izz, i.Ixz))
    return d


# --------------------------------------------------------------------------------------------
# transfer functions
# --------------------------------------------------------------------------------------------
def _finite(x):
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def _pairs(roots) -> list[list[float]]:
    return [[float(z.real), float(z.imag)] for z in np.sort_complex(np.asarray(roots, complex))]


@dataclass(frozen=True, eq=False)
class NumericTransferFunction:
    """``output/input = num(s)/den(s)``, coefficients highest power first, ``den`` monic."""

    output: str
    input: str
    num: np.ndarray
    den: np.ndarray

    @property
    def name(self) -> str:
        """``"<output>/<input>"``, e.g. ``"theta/delta_e"``."""
        return f"{self.output}/{self.input}"

    def zeros(self) -> np.ndarray:
        """Roots of the numerator (empty for a constant numerator)."""
        return np.roots(self.num) if self.num.size > 1 else np.zeros(0, complex)

    def poles(self) -> np.ndarray:
        """Roots of the denominator."""
        return np.roots(self.den)

    def relative_degree(self) -> int:
        """``deg den − deg num`` (``len(den)`` for a zero numerator)."""
        if not np.any(self.num):
            return len(self.den)
        return (len(self.den) - 1) - (len(self.num) - 1)

    def to_control(self):
        """The :class:`control.TransferFunction` (imports python-control)."""
        import control

        return control.tf(self.num, self.den, inputs=[self.input], outputs=[self.output],
                          name=self.name)  # fmt: skip

    def to_dict(self) -> dict:
        """JSON-ready ``num``, ``den`` (and the ``zeros`` and ``poles`` as ``[re, im]``)."""
        return {"num": [float(c) for c in self.num], "den": [float(c) for c in self.den],
                "zeros": _pairs(self.zeros()), "poles": _pairs(self.poles())}  # fmt: skip


def transfer_functions(A, B, states: Sequence[str], inputs: Sequence[str]
                       ) -> dict[str, NumericTransferFunction]:
    """Transfer function of every input → state pair of ``x' = A x + B u``.

    Parameters
    ----------
    A : (n, n) array_like
    B : (n, m) array_like
    states, inputs : sequence of str
        Names of the rows of ``A`` and the columns of ``B``.

    Returns
    -------
    dict
        ``{"<state>/<input>": NumericTransferFunction}``, inputs outer, states inner
        (formula in the module notes).

    Examples
    --------
    A pitch-attitude toy ``θ'' = −2θ' − 4θ + 3δ``:

    >>> tf = transfer_functions([[0, 1], [-4, -2]], [[0], [3]], ["theta", "q"], ["delta"])
    >>> tf["theta/delta"].num, tf["theta/delta"].den
    (array([3.]), array([1., 2., 4.]))
    >>> tf["q/delta"].num
    array([3., 0.])
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float).reshape(A.shape[0], -1)
    n = A.shape[0]
    if A.shape != (n, n) or len(states) != n or B.shape[1] != len(inputs):
        raise ValueError(f"A {A.shape}, B {B.shape}: expected A (n, n) with n = {len(states)} "
                         f"states and B (n, {len(inputs)})")  # fmt: skip
    a = np.real(np.poly(A)) if n else np.ones(1)
    out: dict[str, NumericTransferFunction] = {}
    for j, u in enumerate(inputs):
        powers = [B[:, j]]
        for _ in range(1, n):
            powers.append(A @ powers[-1])  # A^k b
        terms = [[a[l] * powers[k - l] for l in range(k + 1)] for k in range(n)]
        num = np.array([np.sum(t, axis=0) for t in terms])
        size = np.array([np.sum(np.abs(t), axis=0) for t in terms])
        # A coefficient below 1e-12 of the terms it sums is cancellation noise: a structural
        # zero (e.g. the zero at s = 0 of q/delta_e, since q = s theta).
        num[np.abs(num) <= 1e-12 * size] = 0.0
        for i, x in enumerate(states):
            c = num[:, i].copy()
            nonzero = np.flatnonzero(c)
            c = c[nonzero[0]:] if nonzero.size else np.zeros(1)
            tf = NumericTransferFunction(x, u, c + 0.0, a.copy())
            out[tf.name] = tf
    return out


# --------------------------------------------------------------------------------------------
# the analysis
# --------------------------------------------------------------------------------------------
def _matrix(M) -> list[list[float]]:
    return [[float(v) for v in row] for row in np.asarray(M)]


def _mode_dict(mode: Mode) -> dict:
    d = {k: (_finite(v) if isinstance(v, float) else v) for k, v in mode.to_dict().items()}
    if mode.eigenvector is not None:
        d["shape"] = {s: [m, p] for s, (m, p) in mode.shape().as_dict().items()}
        d["reference_state"] = mode.reference_state
    return d


def _approximation_dict(a: Approximation, comparison: Comparison | None) -> dict:
    f = a.figures
    d = {
        "name": a.name, "mode": a.mode, "source": a.source, "formula": a.formula,
        "note": a.note,
        "eigenvalue": None if f is None else [float(f.eigenvalue.real), float(f.eigenvalue.imag)],
        "natural_frequency": None if f is None else _finite(f.natural_frequency),
        "damping_ratio": None if f is None else _finite(f.damping_ratio),
        "time_constant": None if f is None else _finite(f.time_constant),
    }  # fmt: skip
    for key in ("natural_frequency_error", "damping_ratio_error", "time_constant_error"):
        d[key] = None if comparison is None else _finite(getattr(comparison, key))
    return d


@dataclass(frozen=True, eq=False)
class ModelAnalysis:
    """Numeric results for one linear model (longitudinal or lateral).

    Attributes
    ----------
    name : str
        ``"longitudinal"`` or ``"lateral"``.
    states, inputs : tuple of str
        Rows of ``A``; columns of ``B`` (longitudinal: ``delta_e`` only).
    A, B : ndarray
        Solved form ``x' = A x + B u`` in the aircraft file's units.
    dimensional_derivatives : dict
        This model's dimensional stability parameters (lateral: with the primed forms).
    modes : tuple of Mode
        Increasing natural frequency.
    approximations : dict of str to Approximation
    comparisons : tuple of Comparison
        Each approximation beside its exact mode, with relative errors.
    transfer_functions : dict of str to NumericTransferFunction
    evaluator : Evaluator
    B_thrust : ndarray or None
        Longitudinal thrust column (not in the JSON ``B``), when the evaluator provides it.
    """

    name: str
    states: tuple
    inputs: tuple
    A: np.ndarray
    B: np.ndarray
    dimensional_derivatives: dict
    modes: tuple
    approximations: dict
    comparisons: tuple
    transfer_functions: dict
    evaluator: Evaluator
    B_thrust: np.ndarray | None = None

    def mode(self, name: str) -> Mode:
        """The mode called ``name``.

        Raises
        ------
        KeyError
            Naming the modes found.
        """
        for m in self.modes:
            if m.name == name:
                return m
        raise KeyError(f"{self.name} model: no mode {name!r}; found "
                       f"{[m.name for m in self.modes]}")  # fmt: skip

    def to_json_dict(self) -> dict:
        """The JSON object of this model (schema in ``docs/analysis.md``)."""
        by_approx = {c.approximation: c for c in self.comparisons}
        return {
            "states": list(self.states),
            "inputs": list(self.inputs),
            "A": _matrix(self.A),
            "B": _matrix(self.B),
            "dimensional_derivatives": {k: _finite(v) for k, v in
                                        self.dimensional_derivatives.items()},
            "modes": [_mode_dict(m) for m in self.modes],
            "transfer_functions": {k: tf.to_dict() for k, tf in self.transfer_functions.items()},
            "approximations": [_approximation_dict(a, by_approx.get(a.name))
                               for a in self.approximations.values()],
            "evaluator": self.evaluator.to_dict(),
        }  # fmt: skip


@dataclass(frozen=True, eq=False)
class Analysis:
    """The numeric analysis of one aircraft at one flight condition (see :func:`analyze`)."""

    aircraft: Aircraft
    flight_condition: dict
    longitudinal: ModelAnalysis
    lateral: ModelAnalysis
    seconds: float = field(default=0.0)

    @property
    def modes(self) -> dict[str, Mode]:
        """All modes of both models by name."""
        return {m.name: m for m in self.longitudinal.modes + self.lateral.modes}

    def to_json_dict(self) -> dict:
        """The JSON document of ``derive analyze --json`` (``docs/analysis.md``).

        Non-finite numbers are written as ``null``.
        """
        ac = self.aircraft
        return {
            "name": ac.name,
            "source": ac.source,
            "units": ac.units,
            "assumed_zero": list(ac.assumed_zero),
            "file": None if ac.path is None else str(ac.path),
            "flight_condition": dict(self.flight_condition),
            "longitudinal": self.longitudinal.to_json_dict(),
            "lateral": self.lateral.to_json_dict(),
        }


def _flight_condition(ac: Aircraft) -> dict:
    u = UNIT_LABELS[ac.units]
    i = ac.inertia_stability
    return {
        "V": ac.V, "rho": ac.rho, "altitude": ac.altitude, "dynamic_pressure": ac.dynamic_pressure,
        "alpha": ac.alpha, "alpha_deg": math.degrees(ac.alpha), "gamma": ac.gamma,
        "gamma_deg": math.degrees(ac.gamma), "mass": ac.mass, "weight": ac.weight, "g": ac.g,
        "CL": float(ac.coefficients["CL"]), "CD": float(ac.coefficients["CD"]),
        "S": ac.S, "b": ac.b, "cbar": ac.cbar,
        "inertia_stability": {"Ixx": i.Ixx, "Iyy": i.Iyy, "Izz": i.Izz, "Ixz": i.Ixz},
        "unit_labels": {"V": u["velocity"], "rho": u["density"], "altitude": u["length"],
                        "dynamic_pressure": u["pressure"], "alpha": "rad", "gamma": "rad",
                        "mass": u["mass"], "weight": u["force"], "g": u["acceleration"],
                        "S": u["area"], "b": u["length"], "cbar": u["length"],
                        "inertia": u["inertia"]},
    }  # fmt: skip


def _model(ac, name, derivs, prefer_generated):
    A, B_all, inputs, ev = state_matrices(ac, name, prefer_generated)
    cols = [inputs.index(u) for u in _INPUTS[name]]
    B = B_all[:, cols]
    B_thrust = B_all[:, inputs.index("thrust")] if "thrust" in inputs else None
    states = _STATES[name]
    if name == "longitudinal":
        modes = longitudinal_modes(A, states)
        prefixes = _LONGITUDINAL_PREFIX
    else:
        modes = lateral_modes(A, states)
        prefixes = _LATERAL_PREFIX
    mine = {k: v for k, v in derivs.items() if k.startswith(prefixes)}
    approx = approximations(name, {**mine, "U0": ac.V, "g": ac.g})
    comps = compare_with_approximations(modes, approx)
    tfs = transfer_functions(A, B, states, _INPUTS[name])
    return ModelAnalysis(name, states, _INPUTS[name], A, B, mine, tuple(modes), approx,
                         tuple(comps), tfs, ev, B_thrust)  # fmt: skip


def analyze(aircraft: Aircraft, prefer_generated: bool = True) -> Analysis:
    """Analyse an aircraft at its flight condition: A, B, derivatives, modes, transfer functions.

    Parameters
    ----------
    aircraft : Aircraft
        From :func:`derive.data.load_aircraft`.
    prefer_generated : bool
        Use the generated evaluators when importable (default); ``False`` forces the
        lambdified symbolic models.

    Returns
    -------
    Analysis

    Raises
    ------
    derive.modes.ModeIdentificationError
        If a model's roots cannot be grouped into modes (e.g. a lateral matrix with an odd
        number of real roots).

    Examples
    --------
    >>> from derive.data import load_aircraft
    >>> an = analyze(load_aircraft("nt33a_power_approach"))
    >>> [m.name for m in an.longitudinal.modes]
    ['phugoid', 'short_period']
    >>> sp = an.longitudinal.mode("short_period")
    >>> round(sp.natural_frequency, 2), round(sp.damping_ratio, 2)   # CR-2144: 1.59, 0.622
    (1.59, 0.62)
    >>> an.to_json_dict()["lateral"]["inputs"]
    ['delta_a', 'delta_r']
    """
    start = time.perf_counter()
    derivs = dimensional_derivative_values(aircraft, prefer_generated)
    lon = _model(aircraft, "longitudinal", derivs, prefer_generated)
    lat = _model(aircraft, "lateral", derivs, prefer_generated)
    return Analysis(aircraft, _flight_condition(aircraft), lon, lat,
                    time.perf_counter() - start)  # fmt: skip
