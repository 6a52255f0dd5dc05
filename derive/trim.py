"""Steady, wings-level, straight flight of the nonlinear model: the trim.

:func:`trim` finds the equilibrium of the generated 12-state model
(``generated.rigid_body``, states ``U V W P Q R Phi Theta Psi xE yE zE``, inputs
``delta_e delta_a delta_r thrust``) at a given airspeed ``V`` and flight-path angle ``γ``.
Wings level and straight means ``V = P = Q = R = Φ = Ψ = 0`` (side velocity, rates, bank,
heading) and ``δa = δr = 0``; the velocity lies in the plane of symmetry at the angle of attack
``α``, so

.. math::

    x(α) = (V \\cos α,\\ 0,\\ V \\sin α,\\ 0, 0, 0,\\ 0,\\ Θ = α + γ,\\ 0,\\ 0, 0, 0).

The unknowns are ``z = (α, δe, T)``, ``T`` the ``thrust`` input; the equations are the surge,
plunge and pitch rows of ``x' = f(x, u, p)``,

.. math::

    r(z) = (U', W', Q')\\big|_{x(α),\\ u = (δe, 0, 0, T)} = 0,

solved by Newton's method with the exact Jacobian of ``generated.rigid_body.jacobians``
chained through ``x(α)``:
``∂r/∂α = f_U (−V sin α) + f_W V cos α + f_Θ``, ``∂r/∂δe = f_δe``, ``∂r/∂T = f_T``. The other
rows of ``f[:9]`` vanish identically at a wings-level point (there is no lateral force or
moment); the position rows give the flight path ``xE' = V cos γ``, ``zE' = −V sin γ``.

The thrust input is what the generated model does with ``u[3]``: a force ``T ıAC`` along the
body x axis through the centre of mass, in the aircraft's force unit (lbf or N), with no
moment (see ``derive.aero.ThrustCoefficients``). It is *added* to the coefficient thrust of the
file, ``pd S [(CTx + CTx_u û) ıSf + (CTz + CTz_u û) kSf]`` and ``CmT``: for a file whose drag
is balanced by ``CTx = CD`` (the Boeing 747) the trim at the reference condition has
``T = 0``; for the constant-thrust files (``CTx = 0``) ``T`` is the whole engine thrust.

``δe`` is the elevator deflection measured from the reference trim deflection about which the
file's derivatives are expanded (``δe = 0`` at the file's condition), and off the reference
condition the aerodynamics are the file's first-order Taylor model in ``û``, ``δα``, ``δe``:
a trim far from the reference is only as good as that model. ``docs/trim.md`` gives the force
balance in wind axes and the figures for the built-in aircraft.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import generated.rigid_body as rb
from derive.analysis import parameter_vector
from derive.data import Aircraft, load_aircraft

__all__ = [
    "MAX_ALPHA_DEG",
    "PERTURBATION_STATES",
    "FlightConditionError",
    "Trim",
    "TrimError",
    "UnphysicalTrimError",
    "perturbation_map",
    "trim",
]

#: Largest |α| accepted at a trim, in degrees: the stability-derivative model is a first-order
#: expansion about the file's α0 and says nothing reliable this far from it (nor near stall).
MAX_ALPHA_DEG = 30.0
#: Perturbation states of the linear models (frozen stability frame), the order of
#: ``derive.linearize.COUPLED_STATES``: longitudinal ``u alpha q theta`` first.
PERTURBATION_STATES = (
    "u", "alpha", "q", "theta", "beta", "p", "r", "phi", "psi", "xE", "yE", "zE",
)  # fmt: skip
#: A thrust below ``-NEGATIVE_THRUST_TOL * W`` counts as negative (round-off stays above it).
NEGATIVE_THRUST_TOL = 1e-9
#: Condition number of the scaled trim Jacobian above which it counts as singular.
_MAX_CONDITION = 1e12
#: Largest Newton step in α, rad (longer steps are scaled down, the direction kept).
_MAX_ALPHA_STEP = 0.1

_ROWS = (0, 2, 4)  # U', W', Q'
_I = {name: k for k, name in enumerate(rb.PARAMETERS)}


class FlightConditionError(ValueError):
    """The requested flight condition (airspeed, flight-path angle) is not a valid input."""


class TrimError(RuntimeError):
    """No trim was found: Newton's method did not converge or its Jacobian is singular.

    Attributes ``aircraft`` (name), ``quantity`` (what failed) and ``value`` (the value found).
    """

    def __init__(self, message: str, *, aircraft: str, quantity: str, value: float):
        super().__init__(message)
        self.aircraft = aircraft
        self.quantity = quantity
        self.value = value


class UnphysicalTrimError(TrimError):
    """A trim exists but needs an unphysical value: negative thrust or |α| > MAX_ALPHA_DEG."""


def perturbation_map(V: float, alpha: float) -> np.ndarray:
    """``T = ∂y/∂x``: perturbation states ``y`` (:data:`PERTURBATION_STATES`, frozen stability
    frame at ``alpha``) in terms of perturbations ``x`` of the body states of
    ``generated.rigid_body``, at a wings-level point of airspeed ``V``.

    ``u = cos α δU + sin α δW`` (airspeed), ``δα = (−sin α δU + cos α δW)/V``, ``β = δV/V``,
    ``p = cos α P + sin α R``, ``r = −sin α P + cos α R``; ``q``, the Euler angles and the
    position are the same. A Jacobian ``A`` of the body states becomes ``T A T⁻¹``, an input
    matrix ``B`` becomes ``T B``.

    Parameters
    ----------
    V : float
        Airspeed of the steady point.
    alpha : float
        Angle of attack of the steady point, rad (the frozen stability frame's orientation).

    Returns
    -------
    numpy.ndarray
        ``(12, 12)`` matrix.

    Examples
    --------
    >>> T = perturbation_map(100.0, 0.0)
    >>> float(T[1, 2]), float(T[4, 1]), float(T[6, 5])
    (0.01, 0.01, 1.0)
    """
    T = np.zeros((12, 12))
    ca, sa = math.cos(alpha), math.sin(alpha)
    T[0, [0, 2]] = ca, sa
    T[1, [0, 2]] = -sa / V, ca / V
    T[2, 4] = 1.0
    T[3, 7] = 1.0
    T[4, 1] = 1.0 / V
    T[5, [3, 5]] = ca, sa
    T[6, [3, 5]] = -sa, ca
    for row, col in ((7, 6), (8, 8), (9, 9), (10, 10), (11, 11)):
        T[row, col] = 1.0
    return T


@dataclass(frozen=True, eq=False)
class Trim:
    """A steady, wings-level, straight flight equilibrium of ``generated.rigid_body``.

    Attributes
    ----------
    aircraft : str
        Name of the aircraft.
    V, gamma : float
        Airspeed and flight-path angle (rad) of the trim.
    alpha, delta_e, thrust : float
        The solution: angle of attack (rad), elevator deflection from the reference trim
        deflection (rad), thrust input (force along ıAC, lbf or N).
    x, u, p : numpy.ndarray
        State (12,), input (4,) and parameter vector (``rb.PARAMETERS`` order, body-axis
        inertias) of the equilibrium; read-only.
    f : numpy.ndarray
        ``rb.state_derivative(x, u, p)`` at the solution (12,); ``f[9:]`` is the flight path.
    residual : float
        ``max |f[:9]|`` (mixed units: length/s², rad/s², rad/s).
    iterations : int
        Newton iterations taken.
    weight : float
        ``m g``, for :attr:`thrust_to_weight`.
    """

    aircraft: str
    V: float
    gamma: float
    alpha: float
    delta_e: float
    thrust: float
    x: np.ndarray
    u: np.ndarray
    p: np.ndarray
    f: np.ndarray
    residual: float
    iterations: int
    weight: float

    @property
    def theta(self) -> float:
        """Pitch attitude ``Θ = α + γ``, rad."""
        return float(self.x[7])

    @property
    def reference_alpha(self) -> float:
        """The file's ``α0``, about which the stability derivatives are expanded, rad."""
        return float(self.p[_I["alpha"]])

    @property
    def total_thrust(self) -> float:
        """Component along ıAC of all the thrust force: the input :attr:`thrust` plus the
        coefficient thrust ``pd S [(CTx + CTx_u û) ıSf + (CTz + CTz_u û) kSf]`` of the file.
        The two are the same for a constant-thrust file (``CTx = CTz = 0``)."""
        return self.thrust + _coefficient_thrust(self.p, self.V)

    @property
    def thrust_to_weight(self) -> float:
        """``total_thrust / W``."""
        return self.total_thrust / self.weight

    def jacobians(self) -> tuple[np.ndarray, np.ndarray]:
        """The numeric linearization at the trim in the body states of the nonlinear model.

        Returns
        -------
        A : numpy.ndarray
            ``∂f/∂x``, shape (12, 12), rows and columns in ``rb.STATES`` order.
        B : numpy.ndarray
            ``∂f/∂u``, shape (12, 4), columns in ``rb.INPUTS`` order.

        Examples
        --------
        >>> A, B = trim("boeing747_cruise").jacobians()
        >>> A.shape, B.shape
        ((12, 12), (12, 4))
        """
        _, A, B = rb.jacobians(self.x, self.u, self.p)
        return A, B

    def perturbation_jacobians(self) -> tuple[np.ndarray, np.ndarray]:
        """The linearization at the trim in the perturbation states of the linear models.

        ``T A T⁻¹`` and ``T B`` with ``T = perturbation_map(V, alpha)``: states
        :data:`PERTURBATION_STATES` (the frozen stability frame at the *trim* α, not the
        file's α0), inputs ``rb.INPUTS``. The block ``[:4, :4]`` is the longitudinal model
        ``u alpha q theta``, ``[4:8, 4:8]`` the lateral model ``beta p r phi``.

        Returns
        -------
        A : numpy.ndarray
            Shape (12, 12).
        B : numpy.ndarray
            Shape (12, 4).

        Examples
        --------
        >>> A, B = trim("navion_sea_level").perturbation_jacobians()
        >>> bool(abs(A[0, 1]) > 0), bool(A[0, 4] == 0)  # u' depends on alpha, not on beta
        (True, True)
        """
        A, B = self.jacobians()
        T = perturbation_map(self.V, self.alpha)
        return T @ A @ np.linalg.inv(T), T @ B


def _coefficient_thrust(p: np.ndarray, V: float) -> float:
    """Component along ıAC of the coefficient thrust ``pd S [(CTx + CTx_u û) ıSf + (CTz +
    CTz_u û) kSf]`` at airspeed ``V`` (``ıSf·ıAC = cos α0``, ``kSf·ıAC = −sin α0``)."""
    V0, a0 = p[_I["V"]], p[_I["alpha"]]
    uh = (V - V0) / V0
    pdS = 0.5 * p[_I["rho"]] * V * V * p[_I["S"]]
    cx = p[_I["CTx"]] + p[_I["CTx_u"]] * uh
    cz = p[_I["CTz"]] + p[_I["CTz_u"]] * uh
    return float(pdS * (cx * math.cos(a0) - cz * math.sin(a0)))


def _aircraft(aircraft: Aircraft | str | Path) -> Aircraft:
    if isinstance(aircraft, Aircraft):
        return aircraft
    if isinstance(aircraft, str | Path):
        return load_aircraft(aircraft)
    raise TypeError(
        f"aircraft: expected a derive.data.Aircraft, a built-in aircraft name or a path, "
        f"found {type(aircraft).__name__}; load it with derive.data.load_aircraft"
    )


def _state(V: float, alpha: float, gamma: float) -> np.ndarray:
    x = np.zeros(12)
    x[0], x[2], x[7] = V * math.cos(alpha), V * math.sin(alpha), alpha + gamma
    return x


def _check_condition(name: str, V: float, gamma: float) -> None:
    problems = []
    if not (math.isfinite(V) and V > 0):
        problems.append(f"V = {V!r}: expected a finite airspeed > 0 in the aircraft's length "
                        "unit per second; pass e.g. V=ac.V (the reference airspeed)")
    if not (math.isfinite(gamma) and abs(gamma) < math.pi / 2):
        problems.append(f"gamma = {gamma!r} rad: expected a finite flight-path angle with "
                        "|gamma| < pi/2 (steady flight cannot be vertical); pass radians, "
                        "e.g. gamma=np.radians(3.0)")
    if problems:
        raise FlightConditionError(f"trim of {name!r}: " + "; ".join(problems))


def trim(
    aircraft: Aircraft | str | Path,
    *,
    V: float | None = None,
    gamma: float | None = None,
    tol: float = 1e-12,
    max_iter: int = 50,
    allow_negative_thrust: bool = False,
) -> Trim:
    """Steady, wings-level, straight flight of ``generated.rigid_body`` at ``V`` and ``gamma``.

    Solves ``U' = W' = Q' = 0`` for the angle of attack ``α``, the elevator ``δe`` and the
    thrust input ``T`` by Newton's method (see the module docstring), starting from the file's
    ``α0``, ``δe = 0``, ``T = 0``.

    Parameters
    ----------
    aircraft : Aircraft, str or Path
        An aircraft, a built-in aircraft name or an aircraft file.
    V : float, optional
        Airspeed in the aircraft's length unit per second; default the reference ``aircraft.V``.
    gamma : float, optional
        Flight-path angle, rad, positive climbing; default the reference ``aircraft.gamma``.
    tol : float
        Convergence test on the dimensionless residual
        ``max(|U'|/g, |W'|/g, |Q'| Iyy/(m g c̄))`` (forces per weight, pitching moment per
        ``W c̄``).
    max_iter : int
        Largest number of Newton iterations.
    allow_negative_thrust : bool
        Return a trim whose :attr:`Trim.total_thrust` is negative (a drag device, or a steep
        descent) instead of raising :class:`UnphysicalTrimError`. A negative thrust *input*
        alone is accepted: on top of a file's coefficient thrust it is a throttle reduction.

    Returns
    -------
    Trim

    Raises
    ------
    FlightConditionError
        ``V`` not finite and positive, or ``|gamma| >= pi/2`` (a ``ValueError``).
    TrimError
        Newton's method did not converge in ``max_iter`` iterations, or its Jacobian is
        singular (a ``RuntimeError``).
    UnphysicalTrimError
        The solution needs ``|α| > MAX_ALPHA_DEG`` or (unless ``allow_negative_thrust``) a
        negative total thrust (a :class:`TrimError`).

    Examples
    --------
    The NT-33A file assumes constant thrust (``CTx = 0``), so the thrust input carries the
    drag, and its component along the lift lowers α slightly below the file's 2.2°:

    >>> import numpy as np
    >>> t = trim("nt33a_power_approach")
    >>> round(float(np.degrees(t.alpha)), 3), round(t.thrust), round(t.thrust_to_weight, 4)
    (2.16, 1952, 0.1654)
    >>> bool(t.residual < 1e-12), t.theta == t.alpha
    (True, True)
    """
    ac = _aircraft(aircraft)
    name = ac.name
    V = float(ac.V if V is None else V)
    gamma = float(ac.gamma if gamma is None else gamma)
    _check_condition(name, V, gamma)
    if not (isinstance(max_iter, int) and max_iter >= 0) or not (math.isfinite(tol) and tol > 0):
        raise ValueError(
            f"trim of {name!r}: max_iter = {max_iter!r}, tol = {tol!r}; expected an integer "
            "max_iter >= 0 and a finite tol > 0 (defaults 50 and 1e-12)"
        )
    p = parameter_vector(ac, rb)  # body-axis inertias, as rb.INERTIA_AXES says
    m, g, Iyy, cbar = (p[_I[k]] for k in ("m", "g", "Iyy", "cbar"))
    scale = np.array([1.0 / g, 1.0 / g, Iyy / (m * g * cbar)])

    z = np.array([ac.alpha, 0.0, 0.0])  # alpha, delta_e, thrust
    u = np.zeros(4)
    dx_dalpha = np.zeros(12)
    worst = math.inf
    for iteration in range(max_iter + 1):
        alpha = z[0]
        x = _state(V, alpha, gamma)
        u[0], u[3] = z[1], z[2]
        f, dfdx, dfdu = rb.jacobians(x, u, p)
        r = f[list(_ROWS)]
        worst = float(np.max(np.abs(r * scale)))
        if worst <= tol:
            break
        if iteration == max_iter:
            raise TrimError(
                f"trim of {name!r} at V = {V:g}, gamma = {math.degrees(gamma):g} deg: Newton's "
                f"method did not converge in {max_iter} iterations; last residual "
                f"max(|U'|/g, |W'|/g, |Q'| Iyy/(m g cbar)) = {worst:.3g} > tol = {tol:g} at "
                f"alpha = {math.degrees(alpha):.4g} deg, delta_e = {math.degrees(z[1]):.4g} "
                f"deg, thrust = {z[2]:.6g}; try a condition nearer the reference (V = "
                f"{ac.V:g}, gamma = {math.degrees(ac.gamma):g} deg), a larger max_iter or a "
                "looser tol",
                aircraft=name, quantity="residual", value=worst,
            )
        dx_dalpha[0], dx_dalpha[2], dx_dalpha[7] = -V * math.sin(alpha), V * math.cos(alpha), 1
        J = np.column_stack((dfdx[_ROWS, :] @ dx_dalpha, dfdu[_ROWS, 0], dfdu[_ROWS, 3]))
        Js = J * scale[:, None]
        if not np.isfinite(Js).all() or np.linalg.cond(Js) > _MAX_CONDITION:
            raise TrimError(
                f"trim of {name!r}: the Jacobian d(U', W', Q')/d(alpha, delta_e, thrust) is "
                f"singular at alpha = {math.degrees(alpha):.4g} deg, so alpha, delta_e and "
                "thrust cannot be solved for; check the elevator and pitch derivatives of "
                f"the file: Cm_de (found {p[_I['Cm_de']]:g}), CL_de (found "
                f"{p[_I['CL_de']]:g}) and Cm_alpha (found {p[_I['Cm_alpha']]:g}); the pitch "
                "balance needs Cm_de or Cm_alpha non-zero and the lift balance CL_alpha or CL_de",
                aircraft=name, quantity="jacobian", value=float(np.linalg.cond(Js)),
            )
        step = np.linalg.solve(Js, -r * scale)
        if abs(step[0]) > _MAX_ALPHA_STEP:
            step *= _MAX_ALPHA_STEP / abs(step[0])
        z = z + step

    alpha, delta_e, thrust = (float(v) for v in z)
    if abs(alpha) > math.radians(MAX_ALPHA_DEG):
        raise UnphysicalTrimError(
            f"trim of {name!r} at V = {V:g}, gamma = {math.degrees(gamma):g} deg: alpha = "
            f"{math.degrees(alpha):.4g} deg, beyond +-{MAX_ALPHA_DEG:g} deg; the "
            f"stability-derivative model is an expansion about alpha0 = "
            f"{math.degrees(ac.alpha):.4g} deg and is not valid there (nor near stall); choose "
            f"an airspeed nearer the reference V = {ac.V:g}",
            aircraft=name, quantity="alpha", value=alpha,
        )
    weight = float(m * g)
    total = thrust + _coefficient_thrust(p, V)
    if total < -NEGATIVE_THRUST_TOL * weight and not allow_negative_thrust:
        raise UnphysicalTrimError(
            f"trim of {name!r} at V = {V:g}, gamma = {math.degrees(gamma):g} deg: total "
            f"thrust along the body x axis = {total:.6g} (T/W = {total / weight:.4g}; thrust "
            f"input {thrust:.6g} plus coefficient thrust {total - thrust:.6g} from CTx = "
            f"{p[_I['CTx']]:g}, CTz = {p[_I['CTz']]:g}), negative: the engine would have to "
            "pull backwards; choose a shallower descent or another airspeed, or pass "
            "allow_negative_thrust=True to accept it (a drag device)",
            aircraft=name, quantity="thrust", value=total,
        )
    for a in (x, u, p, f):  # f, x, u of the last iteration: the solution
        a.setflags(write=False)
    return Trim(
        aircraft=name, V=V, gamma=gamma, alpha=alpha, delta_e=delta_e, thrust=thrust,
        x=x, u=u, p=p, f=f, residual=float(np.max(np.abs(f[:9]))),
        iterations=iteration, weight=weight,
    )
