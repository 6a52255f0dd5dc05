"""Trim of the nonlinear model (derive.trim): equilibrium of every built-in aircraft, the
wind-axis force balance worked by hand, climbs, a 60 s simulation from the trim, the
linearization at the trim against the generated linear model, and the errors."""

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import generated.longitudinal as lon
import generated.rigid_body as rb
from derive.analysis import parameter_vector
from derive.data import builtin_aircraft, load_aircraft
from derive.trim import (
    PERTURBATION_STATES,
    FlightConditionError,
    TrimError,
    UnphysicalTrimError,
    perturbation_map,
    trim,
)

#: Files without coefficient thrust: the thrust input carries all of it.
CONSTANT_THRUST = [n for n in builtin_aircraft()
                   if all(load_aircraft(n).coefficients[k] == 0 for k in ("CTx", "CTz", "CmT"))]
GAMMAS = {"level": 0.0, "climb 3 deg": math.radians(3.0), "descent 2 deg": math.radians(-2.0)}


def test_three_builtin_aircraft_have_constant_thrust_files():
    expected = {"f4c_power_approach", "navion_sea_level", "nt33a_power_approach"}
    assert expected <= set(CONSTANT_THRUST) and "boeing747_cruise" not in CONSTANT_THRUST


@pytest.mark.parametrize("gamma", GAMMAS.values(), ids=GAMMAS.keys())
@pytest.mark.parametrize("name", builtin_aircraft())
def test_trim_is_an_equilibrium_of_steady_wings_level_flight(name, gamma):
    ac = load_aircraft(name)
    t = trim(ac, gamma=gamma)
    f = rb.state_derivative(t.x, t.u, t.p)
    np.testing.assert_array_equal(f, t.f)
    assert t.residual == np.max(np.abs(f[:9]))
    assert np.abs(f[[0, 1, 2]]).max() < 1e-11 * ac.g  # U' V' W'
    assert np.abs(f[[3, 4, 5]]).max() < 1e-11 * ac.g / ac.cbar  # P' Q' R'
    assert np.abs(f[6:9]).max() < 1e-14  # Euler rates
    assert t.theta == t.x[7] == pytest.approx(t.alpha + gamma, abs=1e-15)
    assert t.x[0] == pytest.approx(t.V * math.cos(t.alpha), rel=1e-15)
    assert t.x[2] == pytest.approx(t.V * math.sin(t.alpha), rel=1e-15)
    np.testing.assert_array_equal(t.x[[1, 3, 4, 5, 6, 8, 9, 10, 11]], 0)
    np.testing.assert_array_equal(t.u[[1, 2]], 0)
    assert (t.u[0], t.u[3]) == (t.delta_e, t.thrust)
    # straight flight along the flight path: xE' = V cos(gamma), zE' = -V sin(gamma), z down
    np.testing.assert_allclose(f[9:], [t.V * math.cos(gamma), 0, -t.V * math.sin(gamma)],
                               rtol=1e-12, atol=1e-12 * t.V)
    assert t.total_thrust > 0 and abs(t.alpha) < math.radians(20)


def test_trim_arrays_are_read_only():
    t = trim("navion_sea_level")
    with pytest.raises(ValueError, match="read-only"):
        t.x[0] = 0.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        t.alpha = 0.0


def test_boeing747_trims_exactly_at_its_reference_condition():
    """Its file balances drag with coefficient thrust (CTx = CD) and has CL = W/(pd S), so the
    reference point itself is the trim: no extra thrust, no elevator."""
    ac = load_aircraft("boeing747_cruise")
    assert ac.coefficients["CTx"] == ac.coefficients["CD"]
    t = trim(ac)
    assert t.alpha == pytest.approx(ac.alpha, abs=1e-12)
    assert abs(t.delta_e) < 1e-12
    assert abs(t.thrust) < 1e-9 * ac.weight
    assert t.V == ac.V and t.gamma == ac.gamma == 0.0


@pytest.mark.parametrize("gamma", GAMMAS.values(), ids=GAMMAS.keys())
@pytest.mark.parametrize("name", builtin_aircraft())
def test_trim_satisfies_the_wind_axis_force_balance_worked_by_hand(name, gamma):
    """Thrust force F = T iAC + pd S (CTx iSf + CTz kSf), T along the body x axis at angle
    alpha to the velocity: F.iW = D + W sin(gamma), L - F.kW = W cos(gamma), Cm + CmT = 0,
    with the file's Taylor models of CL, CD, Cm in alpha - alpha0 and delta_e (V = V0)."""
    ac = load_aircraft(name)
    c = ac.coefficients
    t = trim(ac, gamma=gamma)
    a, a0, de = t.alpha, ac.alpha, t.delta_e
    pdS = ac.dynamic_pressure * ac.S
    W = ac.weight
    lift = pdS * (c["CL"] + c["CL_alpha"] * (a - a0) + c["CL_de"] * de)
    drag = pdS * (c["CD"] + c["CD_alpha"] * (a - a0) + c["CD_de"] * de)
    cm = c["Cm"] + c["Cm_alpha"] * (a - a0) + c["Cm_de"] * de + c["CmT"] + c["CmT_alpha"] * (a - a0)
    # unit vectors in body axes (x forward, z down)
    iW, kW = np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])
    iSf, kSf = np.array([math.cos(a0), math.sin(a0)]), np.array([-math.sin(a0), math.cos(a0)])
    F = t.thrust * np.array([1.0, 0.0]) + pdS * (c["CTx"] * iSf + c["CTz"] * kSf)
    assert F @ iW - drag - W * math.sin(gamma) == pytest.approx(0, abs=1e-10 * W)
    assert lift - F @ kW - W * math.cos(gamma) == pytest.approx(0, abs=1e-10 * W)
    assert cm == pytest.approx(0, abs=1e-12)
    assert t.total_thrust == pytest.approx(F[0], rel=1e-12)


def test_boeing747_descends_on_a_reduced_throttle():
    """Its coefficient thrust CTx pd S balances the drag in level flight, so a 2 deg descent
    needs a negative thrust input (less throttle), about -W sin(2 deg); the total stays > 0."""
    ac = load_aircraft("boeing747_cruise")
    gamma = math.radians(-2.0)
    t = trim(ac, gamma=gamma)
    assert t.thrust == pytest.approx(ac.weight * math.sin(gamma), rel=0.02)
    assert t.total_thrust == pytest.approx(
        t.thrust + ac.coefficients["CTx"] * ac.dynamic_pressure * ac.S * math.cos(ac.alpha))
    assert 0 < t.thrust_to_weight < trim(ac).thrust_to_weight


def test_navion_climb_needs_about_weight_times_sin_gamma_more_thrust():
    """Climbing at 3 deg the thrust must also lift W sin(gamma) along the path; the lift
    needed falls to W cos(gamma), so alpha falls a little and the drag with it."""
    ac = load_aircraft("navion_sea_level")
    gamma = math.radians(3.0)
    level, climb = trim(ac), trim(ac, gamma=gamma)
    extra = climb.thrust - level.thrust
    assert extra == pytest.approx(ac.weight * math.sin(gamma), rel=0.01)
    assert climb.alpha < level.alpha
    assert climb.theta == pytest.approx(climb.alpha + gamma, abs=1e-15)


@pytest.mark.parametrize("name", builtin_aircraft())
def test_sixty_second_simulation_from_the_trim_stays_put(name):
    t = trim(name)
    sol = solve_ivp(lambda s, x: rb.state_derivative(x, t.u, t.p), (0.0, 60.0), np.array(t.x),
                    method="DOP853", rtol=1e-10, atol=1e-12)
    assert sol.success
    U, W, theta = sol.y[0], sol.y[2], sol.y[7]
    assert np.abs(np.hypot(U, W) - t.V).max() < 1e-9 * t.V
    assert np.abs(np.arctan2(W, U) - t.alpha).max() < 1e-9
    assert np.abs(theta - t.theta).max() < 1e-9
    np.testing.assert_allclose(sol.y[[1, 3, 4, 5, 6, 8]], 0, atol=1e-9)


def test_nt33a_left_untrimmed_at_its_file_condition_does_not_stay_put():
    """The contrast to the test above: at alpha0 with no thrust input the NT-33A decelerates
    (U' = -5.3 ft/s^2 at t = 0) and has lost more than 10 ft/s after 60 s."""
    t = trim("nt33a_power_approach")
    a0 = t.reference_alpha
    x0 = np.array([t.V * math.cos(a0), 0, t.V * math.sin(a0), 0, 0, 0, 0, a0, 0, 0, 0, 0])
    assert rb.state_derivative(x0, np.zeros(4), t.p)[0] == pytest.approx(-5.33, abs=0.01)
    sol = solve_ivp(lambda s, x: rb.state_derivative(x, np.zeros(4), t.p), (0.0, 60.0), x0,
                    method="DOP853", rtol=1e-8, atol=1e-10)
    assert np.abs(np.hypot(sol.y[0], sol.y[2]) - t.V).max() > 10.0


def test_perturbation_map_is_that_of_the_linearization_tests():
    from derive.linearize import COUPLED_STATES
    from tests.test_linearize import perturbation_map as reference_map

    assert PERTURBATION_STATES == COUPLED_STATES
    np.testing.assert_array_equal(perturbation_map(123.0, 0.2), reference_map(123.0, 0.2))


def _longitudinal(ac):
    A, _ = lon.state_matrices(parameter_vector(ac.parameters("stability"), lon.PARAMETERS))
    return A


def _sorted(eigenvalues):
    return np.array(sorted(eigenvalues, key=lambda z: (abs(z), z.imag)))


def test_boeing747_jacobian_at_trim_has_the_eigenvalues_of_the_generated_linear_model():
    ac = load_aircraft("boeing747_cruise")
    A, B = trim(ac).perturbation_jacobians()
    A_lin = _longitudinal(ac)
    np.testing.assert_allclose(A[:4, :4], A_lin, rtol=1e-9, atol=1e-9 * np.abs(A_lin).max())
    got, want = _sorted(np.linalg.eigvals(A[:4, :4])), _sorted(np.linalg.eigvals(A_lin))
    np.testing.assert_allclose(got, want, rtol=1e-9)
    # the longitudinal block does not see the lateral states, nor they delta_e and thrust
    np.testing.assert_array_equal(A[:4, 4:9], 0)
    np.testing.assert_array_equal(B[4:9, [0, 3]], 0)


@pytest.mark.parametrize("gamma", GAMMAS.values(), ids=GAMMAS.keys())
@pytest.mark.parametrize("name", CONSTANT_THRUST)
def test_linear_model_X_alpha_misses_weight_lift_mismatch_and_thrust_line_rotation(name, gamma):
    """X_alpha = (L - dD/dalpha)/m in the frozen stability frame (the lift rotates into its x
    axis). The generated linear model takes the file's lift pd S CL; at the true trim the lift
    is W cos(gamma) - T sin(alpha) (the thrust carries the rest, and does not rotate)."""
    ac = load_aircraft(name)
    t = trim(ac, gamma=gamma)
    A, _ = t.perturbation_jacobians()
    gap = A[0, 1] - _longitudinal(ac)[0, 1]
    pdS = ac.dynamic_pressure * ac.S
    predicted = (ac.g * math.cos(gamma) - pdS * ac.coefficients["CL"] / ac.mass
                 - t.thrust * math.sin(t.alpha) / ac.mass)
    assert gap == pytest.approx(predicted, rel=1e-9, abs=1e-12)
    assert abs(gap) > 0.05  # the effect is not negligible for these files


@pytest.mark.parametrize("name", CONSTANT_THRUST)
def test_modes_at_the_trim_are_near_those_of_the_generated_linear_model(name):
    """Short period within 0.2 %, phugoid within 2 % (docs/trim.md tabulates them)."""
    ac = load_aircraft(name)
    A, _ = trim(ac).perturbation_jacobians()
    got, want = _sorted(np.linalg.eigvals(A[:4, :4])), _sorted(np.linalg.eigvals(_longitudinal(ac)))
    phugoid, short = slice(0, 2), slice(2, 4)
    assert np.abs(got[short] - want[short]).max() < 2e-3 * abs(want[3])
    assert np.abs(got[phugoid] - want[phugoid]).max() < 2e-2 * abs(want[1])
    assert np.abs(got - want).max() > 1e-6 * abs(want).max()  # but they are not equal


# -------------------------------------------------------------------------------- errors
BAD_CONDITIONS = {
    "zero airspeed": (dict(V=0.0), "V = 0.0"),
    "negative airspeed": (dict(V=-100.0), "V = -100.0"),
    "nan airspeed": (dict(V=float("nan")), "V = nan"),
    "infinite airspeed": (dict(V=float("inf")), "V = inf"),
    "vertical climb": (dict(gamma=math.pi / 2), r"\|gamma\| < pi/2"),
    "beyond vertical": (dict(gamma=-2.0), "gamma = -2.0 rad"),
    "nan gamma": (dict(gamma=float("nan")), "gamma = nan"),
}


@pytest.mark.parametrize(("kwargs", "match"), BAD_CONDITIONS.values(), ids=BAD_CONDITIONS.keys())
def test_invalid_flight_condition_is_refused(kwargs, match):
    with pytest.raises(FlightConditionError, match=match) as info:
        trim("navion_sea_level", **kwargs)
    assert isinstance(info.value, ValueError)
    assert "Navion" in str(info.value)


def test_both_bad_airspeed_and_flight_path_angle_are_reported_at_once():
    with pytest.raises(FlightConditionError, match=r"V = -1.0.*; gamma = 3.0 rad"):
        trim("navion_sea_level", V=-1.0, gamma=3.0)


def test_newton_that_runs_out_of_iterations_reports_residual_and_fix():
    with pytest.raises(TrimError, match=r"did not converge in 1 iterations; last residual") as e:
        trim("f4c_power_approach", max_iter=1)
    assert isinstance(e.value, RuntimeError) and not isinstance(e.value, UnphysicalTrimError)
    assert e.value.quantity == "residual" and e.value.value > 1e-12
    assert "larger max_iter" in str(e.value) and "F-4C" in str(e.value)


def test_steep_descent_needing_negative_thrust_is_refused_unless_allowed():
    gamma = math.radians(-10.0)  # Navion: W sin(10 deg) = 478 lbf > drag 336 lbf
    negative = r"total thrust along the body x axis = -\d+.*allow_negative_thrust"
    with pytest.raises(UnphysicalTrimError, match=negative) as e:
        trim("navion_sea_level", gamma=gamma)
    assert e.value.quantity == "thrust" and e.value.value < -100
    t = trim("navion_sea_level", gamma=gamma, allow_negative_thrust=True)
    assert t.thrust == pytest.approx(e.value.value, rel=1e-12)
    assert t.residual < 1e-10


def test_slow_flight_beyond_thirty_degrees_alpha_is_refused():
    with pytest.raises(UnphysicalTrimError, match=r"alpha = \d+.* deg, beyond \+-30 deg") as e:
        trim("navion_sea_level", V=50.0)
    assert e.value.quantity == "alpha" and e.value.value > math.radians(30)


def test_aircraft_without_elevator_cannot_be_trimmed_off_its_pitch_balance():
    """Without elevator derivatives delta_e does nothing: the Jacobian loses a column."""
    ac = load_aircraft("nt33a_power_approach")
    dead = {**ac.coefficients, "Cm_de": 0.0, "CL_de": 0.0, "CD_de": 0.0}
    with pytest.raises(TrimError, match=r"singular.*Cm_de \(found 0\), CL_de \(found 0\)"):
        trim(dataclasses.replace(ac, coefficients=dead))


def test_aircraft_without_pitching_moment_from_elevator_trims_with_alpha_fixed_by_cm():
    """Cm_de = 0 alone is not singular: the pitch balance Cm_alpha (alpha - alpha0) = 0 fixes
    alpha at alpha0 and the elevator's lift CL_de delta_e takes up the lift balance."""
    ac = load_aircraft("nt33a_power_approach")
    t = trim(dataclasses.replace(ac, coefficients={**ac.coefficients, "Cm_de": 0.0}))
    assert t.alpha == pytest.approx(ac.alpha, abs=1e-12)
    assert t.delta_e < 0 and t.residual < 1e-10


@pytest.mark.parametrize(("kwargs", "match"), [
    (dict(max_iter=-1), "max_iter = -1"), (dict(tol=0.0), "tol = 0.0"),
    (dict(tol=float("nan")), "tol = nan"), (dict(max_iter=2.5), "max_iter = 2.5"),
], ids=["negative max_iter", "zero tol", "nan tol", "fractional max_iter"])
def test_bad_solver_settings_are_value_errors(kwargs, match):
    with pytest.raises(ValueError, match=match):
        trim("navion_sea_level", **kwargs)


def test_aircraft_of_the_wrong_type_is_a_type_error():
    with pytest.raises(TypeError, match="expected a derive.data.Aircraft"):
        trim(3.0)
