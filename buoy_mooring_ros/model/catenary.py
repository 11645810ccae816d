"""
Irvine's elastic catenary: the static shape of one anchored mooring line.

The paper's closed-form check (Raman-Nair & Baddour 2002, §10.1, eqs. (10.1)-(10.5)),
after Irvine, *Cable Structures* (MIT Press 1981), p. 16.

Frame (the paper's Fig. 3), one vertical plane::

        z (up)
        ^            top: held by the force (H, V), at (a, b)
        |          _o
        |        _/
        |     __/     <- s: unstretched arclength, 0 at the anchor, L0 at the top
        |  __/
        o/-----------> x (horizontal, from the anchor towards the top)
     anchor (0, 0)

The line (unstretched length L0, axial stiffness EA, submerged weight per unit length
w = ρ_b g) hangs in tension everywhere; its top end is pulled by the horizontal force H
(towards +x) and the vertical force V (up). The vertical force carried at arclength s is
u(s) = V - w (L0 - s), the tension is T(s) = sqrt(H^2 + u(s)^2) (10.5), the stretch
is Hooke's law, d(stretched length)/ds = 1 + T/EA, and the tangent points along (H, u).
Integrating gives the profile (10.1)-(10.2) and, at s = L0, the span (a, b) (10.3)-(10.4).

The solution is the *suspended* one: nothing supports the line but its two ends, so the
line may dip below the anchor (V < w L0 makes u(0) < 0); seabed contact is not modelled.

Glossary (paper symbol -> argument): L_0 -> ``L0`` (m); E A_0 -> ``EA`` (N); ρ_b g -> ``w``
(N/m); H, V -> ``H``, ``V`` (N); a, b -> ``a``, ``b`` (m); s -> ``s`` (m, unstretched).

Domain of the inverse problems. The span (a, b) is the gradient with respect to (H, V) of
the complementary energy Φ(H, V) = ∫_0^L0 (T + T^2 / (2 EA)) ds, which is strictly convex,
so for a finite EA every span with a >= 0 and any b has exactly one pair (H >= 0, V):
an elastic line always reaches, however far (a taut line just stretches). a = 0 is the
vertical line, H = 0. An inextensible line (EA = inf, allowed) reaches only the spans with
a^2 + b^2 < L0^2.

One module, over the ~400 lines of the style guide: the closed form (10.1)-(10.5), its
inverse problems (the forces that give a span) and the lumped-mass line's catenary
properties share one set of formulas, domain checks and the glossary above; split, each
part would import the other's private helpers.  More than half of it is docstrings.
"""

import math

import numpy as np
from scipy import optimize


# Relative tolerance on the span (a, b), scaled by L0, to which solve_end_forces solves.
SPAN_RTOL = 1e-10
# Bound on ln(H / (w L0)) while solve_end_forces iterates, so that a trial step of the
# solver cannot overflow exp(); the solutions of any sensible line lie far inside it.
LOG_FORCE_LIMIT = 200.0
# Catenary parameter λ = w a / (2 H) used for the initial guess of a taut or nearly taut
# line, where the Peyrot & Goulois estimate of λ goes to 0 (the value MoorPy uses).
TAUT_LAMBDA = 0.2


def submerged_weight_per_length(
    mass_per_length: float, diameter: float, fluid_density: float, gravity: float
) -> float:
    """
    Return the submerged weight per unit length w = ρ_b g of a solid round line (N/m).

    The line's weight in air minus the buoyancy of its own volume, π d^2 / 4 per metre.
    This is the reading of §10.1 ("mass per unit length 50 kg/m, diameter 35 mm") that
    reproduces the paper's analytic tension column and its H = 685.15 N of §10.2, with
    fluid_density = 1025 kg/m^3 and gravity = 9.81 m/s^2.

    Parameters
    ----------
    mass_per_length : float
        Mass per unit length in air (kg/m).
    diameter : float
        Line diameter (m), for the displaced volume.
    fluid_density : float
        Density of the surrounding water ρ_f (kg/m^3).
    gravity : float
        Gravitational acceleration g (m/s^2).

    Returns
    -------
    float
        w (N/m); positive when the line sinks.

    """
    area = math.pi * diameter ** 2 / 4.0
    return (mass_per_length - fluid_density * area) * gravity


def line_properties(line, water) -> tuple:
    """
    Return (L0 m, EA N, w N/m) of a lumped-mass line for the catenary, segments averaged.

    ``line`` and ``water`` are a :class:`~buoy_mooring_ros.model.system.LineConfig` and its
    :class:`~buoy_mooring_ros.model.system.WaterConfig`; EA and the submerged weight w
    (:func:`submerged_weight_per_length`) are the means over the segments.
    """
    area = math.pi / 4.0 * line.diameter**2
    weight = submerged_weight_per_length(line.mass_per_length, line.diameter, water.density,
                                         water.gravity)
    return (float(line.segment_length.sum()), float(np.mean(line.youngs_modulus * area)),
            float(np.mean(weight)))


def profile(s, H: float, V: float, L0: float, EA: float, w: float):
    """
    Return the stretched shape x(s), z(s) of the line, eqs. (10.1)-(10.2).

    Frame of Fig. 3: x horizontal from the anchor towards the top, z up, origin at the
    anchor. H = 0 is the limit H -> 0+ of (10.1)-(10.2): a vertical line, x = 0, which
    folds back on itself at its point of zero tension, s = L0 - V/w, when 0 < V < w L0.

    Parameters
    ----------
    s : array_like, shape (k,) or scalar
        Unstretched arclength from the anchor (m), 0 <= s <= L0.
    H : float
        Horizontal force at the top (N), H >= 0.
    V : float
        Vertical force at the top (N), positive up.
    L0 : float
        Unstretched length of the line (m).
    EA : float
        Axial stiffness E A_0 (N); ``math.inf`` for an inextensible line.
    w : float
        Submerged weight per unit length ρ_b g (N/m).

    Returns
    -------
    x, z : ndarray, shape of ``s``
        Horizontal and vertical position of the point s (m).

    """
    _check_line(L0, EA, w)
    _check_forces(H, V)
    return _profile(_check_arclength(s, L0), H, V, L0, EA, w)


def tension(s, H: float, V: float, L0: float, w: float):
    """
    Return the tension T(s) along the line (N), eq. (10.5).

    Parameters
    ----------
    s : array_like, shape (k,) or scalar
        Unstretched arclength from the anchor (m), 0 <= s <= L0.
    H : float
        Horizontal force at the top (N), H >= 0.
    V : float
        Vertical force at the top (N), positive up.
    L0 : float
        Unstretched length of the line (m).
    w : float
        Submerged weight per unit length ρ_b g (N/m).

    Returns
    -------
    ndarray, shape of ``s``
        T(s) = sqrt(H^2 + (V - w L0 + w s)^2) (N).

    """
    _check_positive('L0', L0)
    _check_positive('w', w)
    _check_forces(H, V)
    s = _check_arclength(s, L0)
    return np.hypot(H, V - w * L0 + w * s)


def span(H: float, V: float, L0: float, EA: float, w: float):
    """
    Return the position (a, b) of the top of the line, eqs. (10.3)-(10.4).

    Parameters
    ----------
    H : float
        Horizontal force at the top (N), H >= 0 (H = 0: vertical line, a = 0).
    V : float
        Vertical force at the top (N), positive up.
    L0 : float
        Unstretched length of the line (m).
    EA : float
        Axial stiffness E A_0 (N); ``math.inf`` for an inextensible line.
    w : float
        Submerged weight per unit length ρ_b g (N/m).

    Returns
    -------
    a, b : float
        Horizontal and vertical distance from the anchor to the top (m), frame of Fig. 3.

    """
    _check_line(L0, EA, w)
    _check_forces(H, V)
    a, b = _profile(np.array(L0, dtype=float), H, V, L0, EA, w)
    return float(a), float(b)


def solve_horizontal_force(a: float, V: float, L0: float, EA: float, w: float) -> float:
    """
    Return the horizontal force H that gives the horizontal span a, solving (10.3).

    This is the paper's §10.2 step: with V known (the net buoyancy shared by the lines),
    find H from the anchor distance a. For a fixed V, a(H) of (10.3) increases strictly
    from 0 (H -> 0+) to infinity (to L0 for EA = inf), because da/dH = L0/EA + ∫ u^2/T^3 ds,
    so the root is unique. It is bracketed by the bounds (with U = max(|V|, |V - w L0|))

    * a(H) >= H L0/EA and a(H) >= L0 H / sqrt(H^2 + U^2)  (T <= sqrt(H^2 + U^2)), so
      a(H_hi) >= a at H_hi = min(a EA / L0, a U / sqrt(L0^2 - a^2) if a < L0);
    * a(H) <= H L0/EA + (2H/w) asinh(w L0 / (2H)) <= H L0/EA + 2 sqrt(H L0 / w)
      (1/T is largest when u spans [-w L0/2, w L0/2]; asinh(y)^2 <= 2y), so
      a(H_lo) <= a/2 at H_lo = min(a EA / (4 L0), w a^2 / (64 L0)),

    and solved for ln H with scipy.optimize.brentq (relative accuracy of H: 1e-14).

    Parameters
    ----------
    a : float
        Horizontal distance from the anchor to the top (m), a >= 0 (a = 0 gives H = 0).
    V : float
        Vertical force at the top (N), positive up.
    L0 : float
        Unstretched length of the line (m).
    EA : float
        Axial stiffness E A_0 (N); ``math.inf`` for an inextensible line.
    w : float
        Submerged weight per unit length ρ_b g (N/m).

    Returns
    -------
    float
        H (N).

    Raises
    ------
    ValueError
        On non-finite or non-positive line properties, a < 0, or, for EA = inf, a >= L0
        (an inextensible line cannot reach).

    """
    _check_line(L0, EA, w)
    _check_finite('V', V)
    _check_finite('a', a)
    if a < 0.0:
        raise ValueError(f'a must be >= 0 (x points from the anchor to the top), got {a!r}')
    if a == 0.0:
        return 0.0
    upper_bounds = []
    if math.isfinite(EA):
        upper_bounds.append(a * EA / L0)
    if a < L0:
        upper_bounds.append(a * max(abs(V), abs(V - w * L0)) / math.sqrt(L0 ** 2 - a ** 2))
    if not upper_bounds:
        raise ValueError(
            f'an inextensible line (EA = inf) of length L0 = {L0!r} m cannot span a = {a!r} m')
    h_hi = min(upper_bounds)
    h_lo = min(a * EA / (4.0 * L0), w * a ** 2 / (64.0 * L0))

    def residual(log_h):
        return span(math.exp(log_h), V, L0, EA, w)[0] - a

    return math.exp(optimize.brentq(residual, math.log(h_lo), math.log(h_hi), xtol=1e-14))


def solve_end_forces(a: float, b: float, L0: float, EA: float, w: float):
    """
    Return the end forces (H, V) that give the span (a, b), solving (10.3)-(10.4).

    Solved with scipy.optimize.root (MINPACK hybrj, analytic Jacobian) in scaled unknowns
    from the usual initial guess (Peyrot & Goulois for a slack line, a straight stretched
    line for a taut one). Where root stalls, on the knee between slack and taut of a
    near-vertical line about as long as its chord, the problem is solved as two nested
    monotone 1-D problems with brentq, which cannot fail. The vertical line (a = 0, H = 0)
    is solved in closed form. The result always reproduces (a, b) to SPAN_RTOL * L0.

    Domain (module docstring): for a finite EA every a >= 0 and every b has exactly one
    solution, slack (L0 much longer than the chord, the line may dip below the anchor) or
    taut (the chord longer than L0: the line stretches); for EA = inf, the chord must be
    shorter than L0.

    Parameters
    ----------
    a : float
        Horizontal distance from the anchor to the top (m), a >= 0.
    b : float
        Height of the top above the anchor (m), any sign.
    L0 : float
        Unstretched length of the line (m).
    EA : float
        Axial stiffness E A_0 (N); ``math.inf`` for an inextensible line.
    w : float
        Submerged weight per unit length ρ_b g (N/m).

    Returns
    -------
    H, V : float
        Horizontal (>= 0) and vertical (positive up) force holding the top (N).

    Raises
    ------
    ValueError
        On non-finite or non-positive line properties, non-finite a or b, a < 0, or, for
        EA = inf, a chord sqrt(a^2 + b^2) >= L0 (an inextensible line cannot reach).
    RuntimeError
        If the solver does not reach the span to SPAN_RTOL (not expected in the domain).

    """
    _check_line(L0, EA, w)
    _check_finite('a', a)
    _check_finite('b', b)
    if a < 0.0:
        raise ValueError(f'a must be >= 0 (x points from the anchor to the top), got {a!r}')
    chord = math.hypot(a, b)
    if not math.isfinite(EA) and chord >= L0:
        raise ValueError(
            f'an inextensible line (EA = inf) of length L0 = {L0!r} m cannot reach a chord'
            f' of {chord!r} m')
    if a == 0.0:
        return 0.0, _vertical_force(b, L0, EA, w)
    forces = _solve_span_root(a, b, L0, EA, w)
    if forces is None:
        forces = _solve_span_nested(a, b, L0, EA, w)
    H, V = float(forces[0]), float(forces[1])
    a_q, b_q = span(H, V, L0, EA, w)
    error = max(abs(a_q - a), abs(b_q - b))
    if not error <= SPAN_RTOL * L0:
        raise RuntimeError(
            f'elastic catenary not solved for a = {a!r} m, b = {b!r} m, L0 = {L0!r} m,'
            f' EA = {EA!r} N, w = {w!r} N/m: span error {error:.3g} m')
    return H, V


def node_positions(anchor, top, L0: float, EA: float, w: float, s):
    """
    Return world-frame positions of the points at arclengths s of a hanging line.

    The line hangs as the elastic catenary (10.1)-(10.2) between the anchor and the top, in
    the vertical plane through both; the end forces come from solve_end_forces. Meant for
    the initial guesses of the lumped-mass model. A vertical chord (top straight above or
    below the anchor) gives H = 0 and a straight vertical line stretched by its weight and
    V (folded back on itself at its point of zero tension if it is longer than the chord).

    Parameters
    ----------
    anchor : array_like, shape (3,)
        Anchor point (m), world frame N (z up).
    top : array_like, shape (3,)
        Top end of the line (m), world frame N.
    L0 : float
        Unstretched length of the line (m).
    EA : float
        Axial stiffness E A_0 (N); ``math.inf`` for an inextensible line.
    w : float
        Submerged weight per unit length ρ_b g (N/m).
    s : array_like, shape (k,)
        Unstretched arclengths from the anchor (m), 0 <= s <= L0, any order.

    Returns
    -------
    ndarray, shape (k, 3)
        Positions (m), world frame N; s = 0 is the anchor and s = L0 the top.

    Raises
    ------
    ValueError
        As solve_end_forces, and for ends that are not finite 3-vectors.

    """
    anchor = _check_point('anchor', anchor)
    top = _check_point('top', top)
    chord = top - anchor
    a = math.hypot(chord[0], chord[1])
    H, V = solve_end_forces(a, chord[2], L0, EA, w)
    x, z = profile(np.atleast_1d(s), H, V, L0, EA, w)
    horizontal = chord[:2] / a if a > 0.0 else np.zeros(2)
    positions = np.empty((x.size, 3))
    positions[:, :2] = anchor[:2] + np.outer(x, horizontal)
    positions[:, 2] = anchor[2] + z
    return positions


def _profile(s: np.ndarray, H: float, V: float, L0: float, EA: float, w: float):
    """
    Evaluate (10.1)-(10.2) at the validated arclengths s (m), returning (x, z) (m).

    The differences of the paper's brackets are evaluated in algebraically equal forms
    that do not subtract nearly equal numbers (which would lose the sag of a taut line,
    H >> w L0, to rounding). With u = V - w L0 + w s, u0 = u(0), T = sqrt(H^2 + u^2),
    T0 = T(0):

    * (H / w) [sqrt(1 + (u/H)^2) - sqrt(1 + (u0/H)^2)] = (T - T0) / w = s (u + u0) / (T + T0);
    * asinh(u/H) - asinh(u0/H) = asinh(w s (u + u0) / (u T0 + u0 T)) when u u0 > 0
      (from sinh(p - q) = sinh p cosh q - cosh p sinh q); as printed otherwise, where the
      two terms do not cancel.

    Both forms are also the limits H -> 0+ of the vertical line.
    """
    u0 = V - w * L0
    u = u0 + w * s
    t0 = math.hypot(H, u0)
    t = np.hypot(H, u)
    total = t + t0
    z = s * (u + u0) / (2.0 * EA) + np.divide(s * (u + u0), total, out=np.zeros_like(s),
                                              where=total > 0.0)
    if H == 0.0:
        return np.zeros_like(s), z
    same_sign = u * u0 > 0.0
    cross = np.divide(w * s * (u + u0), u * t0 + u0 * t, out=np.zeros_like(s),
                      where=same_sign)
    difference = np.where(same_sign, np.arcsinh(cross),
                          np.arcsinh(u / H) - math.asinh(u0 / H))
    x = H * s / EA + H / w * difference
    return x, z


def _solve_span_root(a: float, b: float, L0: float, EA: float, w: float):
    """
    Solve (10.3)-(10.4) for (H, V) (N) with scipy.optimize.root; None if it stalls.

    Unknowns (ln(H / (w L0)), V / (w L0)), residuals (ln(a(H, V) / a), (b(H, V) - b) / L0),
    so that near-vertical lines (a << L0, H << w L0) are as well scaled as taut ones;
    MINPACK hybrj with the analytic Jacobian, from _initial_guess.
    """
    weight = w * L0
    H0, V0 = _initial_guess(a, b, L0, EA, w)

    def residual_and_jacobian(q):
        H = weight * math.exp(min(max(q[0], -LOG_FORCE_LIMIT), LOG_FORCE_LIMIT))
        V = weight * q[1]
        a_q, b_q = span(H, V, L0, EA, w)
        jac = _span_jacobian(H, V, L0, EA, w) * np.array([H, weight])
        jac[0] /= a_q
        jac[1] /= L0
        return np.array([math.log(a_q / a), (b_q - b) / L0]), jac

    q0 = np.array([math.log(H0 / weight), V0 / weight])
    sol = optimize.root(residual_and_jacobian, q0, jac=True, method='hybr',
                        options={'xtol': 1e-13})
    H = weight * math.exp(min(max(sol.x[0], -LOG_FORCE_LIMIT), LOG_FORCE_LIMIT))
    V = weight * sol.x[1]
    a_q, b_q = span(H, V, L0, EA, w)
    if max(abs(a_q - a), abs(b_q - b)) <= SPAN_RTOL * L0:
        return H, V
    return None


def _solve_span_nested(a: float, b: float, L0: float, EA: float, w: float):
    """
    Solve (10.3)-(10.4) for (H, V) (N) as two nested monotone problems with brentq.

    The fallback of solve_end_forces for the knee between slack and taut (a near-vertical
    line about as long as its chord), where the quasi-Newton steps of root stall.
    Inner: for a given H, b(H, V) increases strictly in V (db/dV = L0/EA + ∫ H^2/T^3 ds),
    giving V(H). Outer: along b = const, a(H, V(H)) increases strictly in H (its
    derivative is det(Hessian of Φ) / (db/dV) > 0), from 0 to infinity (to sqrt(L0^2 - b^2)
    for EA = inf), giving H. Both brackets are derived in the comments below.
    """
    weight = w * L0
    beta = b / L0
    # Inner bracket. (T1 - T0) / w = L0 (V + u0) / (T1 + T0) lies in (-L0, L0) and, with
    # T1 + T0 <= |V| + |u0| + 2H, is >= L0 beta once V >= W/2 + H beta / (1 - beta)
    # (and V >= W) and <= L0 beta once V <= W/2 - H |beta| / (1 - |beta|) (and V <= 0);
    # the elastic term L0/EA (V - W/2) has the right sign there. For |b| >= L0 (finite EA
    # only), the elastic term alone brackets: V = W/2 + (b -+ L0) EA / L0.

    def vertical_force(H):
        if abs(beta) < 1.0:
            room = H / (1.0 - abs(beta))
            v_lo = min(0.0, 0.5 * weight - room * max(-beta, 0.0))
            v_hi = max(weight, 0.5 * weight + room * max(beta, 0.0))
        else:
            v_lo = 0.5 * weight + (b - L0) * EA / L0
            v_hi = 0.5 * weight + (b + L0) * EA / L0
        return optimize.brentq(lambda V: span(H, V, L0, EA, w)[1] - b, v_lo, v_hi,
                               xtol=1e-13 * weight, rtol=4 * np.finfo(float).eps)

    # Outer bracket. For any V, a(H) <= H L0/EA + 2 sqrt(H L0 / w) (see
    # solve_horizontal_force), so a(H_lo) <= a/2. a(H) >= H L0/EA gives H_hi for a finite
    # EA; for EA = inf the classical relation sqrt(L0^2 - b^2) = 2 (H/w) sinh(w a / (2H))
    # with sinh(y)/y <= 1 + y^2 (y <= 1) gives a(H_hi) >= a at y = min(1, sqrt(l/a - 1)).
    h_lo = min(a * EA / (4.0 * L0), w * a ** 2 / (64.0 * L0))
    if math.isfinite(EA):
        h_hi = a * EA / L0
    else:
        y = min(1.0, math.sqrt(math.sqrt(L0 ** 2 - b ** 2) / a - 1.0))
        h_hi = w * a / (2.0 * y)

    def horizontal_residual(log_h):
        H = math.exp(log_h)
        return span(H, vertical_force(H), L0, EA, w)[0] - a

    H = math.exp(optimize.brentq(horizontal_residual, math.log(h_lo), math.log(h_hi),
                                 xtol=1e-14, rtol=4 * np.finfo(float).eps))
    return H, vertical_force(H)


def _span_jacobian(H: float, V: float, L0: float, EA: float, w: float) -> np.ndarray:
    """
    Return d(a, b)/d(H, V) of (10.3)-(10.4), shape (2, 2), for H > 0 (m/N).

    It is the Hessian of the complementary energy, hence symmetric positive definite.
    """
    u0 = V - w * L0
    t1 = math.hypot(H, V)
    t0 = math.hypot(H, u0)
    da_dh = (L0 / EA + (math.asinh(V / H) - math.asinh(u0 / H)) / w
             - (V / t1 - u0 / t0) / w)
    da_dv = H / w * (1.0 / t1 - 1.0 / t0)
    db_dv = L0 / EA + (V / t1 - u0 / t0) / w
    return np.array([[da_dh, da_dv], [da_dv, db_dv]])


def _vertical_force(b: float, L0: float, EA: float, w: float) -> float:
    """
    Return V of the vertical line (H = 0) whose top is b above the anchor (N).

    Inverts the H = 0 limit of (10.4), b(V) = L0/EA (V - w L0/2) + (|V| - |V - w L0|)/w,
    which is piecewise linear and strictly increasing in V.
    """
    weight = w * L0
    sag = L0 / EA * 0.5 * weight
    if b >= L0 + sag:
        return weight + (b - L0 - sag) * EA / L0
    if b <= -L0 - sag:
        return (b + L0 + sag) * EA / L0
    return (b + sag + L0) / (L0 / EA + 2.0 / w)


def _initial_guess(a: float, b: float, L0: float, EA: float, w: float):
    """
    Return a starting (H, V) for solve_end_forces (N), a > 0.

    Slack (chord < L0): the Peyrot & Goulois estimate for an inextensible catenary,
    H = w a / (2 λ), V = w (b / tanh λ + L0) / 2, λ = sqrt(3 ((L0^2 - b^2) / a^2 - 1)).
    λ is kept >= TAUT_LAMBDA. Taut: the straight line along the chord carrying the tension
    that stretches L0 to the chord (H at least that of λ = TAUT_LAMBDA), plus half the
    weight on V.
    """
    weight = w * L0
    chord = math.hypot(a, b)
    if chord < L0:
        lam = max(math.sqrt(3.0 * ((L0 ** 2 - b ** 2) / a ** 2 - 1.0)), TAUT_LAMBDA)
        return 0.5 * w * a / lam, 0.5 * w * (b / math.tanh(lam) + L0)
    stretch_tension = EA * (chord / L0 - 1.0)
    H = max(stretch_tension * a / chord, 0.5 * w * a / TAUT_LAMBDA)
    return H, H * b / a + 0.5 * weight


def _check_finite(name: str, value: float) -> None:
    """Raise ValueError unless value is a finite real number."""
    if not math.isfinite(value):
        raise ValueError(f'{name} must be finite, got {value!r}')


def _check_positive(name: str, value: float) -> None:
    """Raise ValueError unless value is a finite positive real number."""
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f'{name} must be positive and finite, got {value!r}')


def _check_line(L0: float, EA: float, w: float) -> None:
    """Raise ValueError unless L0 and w are finite and positive and EA positive."""
    _check_positive('L0', L0)
    _check_positive('w', w)
    if not EA > 0.0:
        raise ValueError(f'EA must be positive (math.inf: inextensible), got {EA!r}')


def _check_forces(H: float, V: float) -> None:
    """Raise ValueError unless H >= 0 and V are finite."""
    _check_finite('H', H)
    _check_finite('V', V)
    if H < 0.0:
        raise ValueError(f'H must be >= 0 (it pulls the top towards +x), got {H!r}')


def _check_arclength(s, L0: float) -> np.ndarray:
    """Return s as a float array, raising ValueError unless 0 <= s <= L0."""
    s = np.asarray(s, dtype=float)
    if not np.all((s >= 0.0) & (s <= L0)):
        raise ValueError(f's must lie in [0, L0 = {L0!r}] m, got {s!r}')
    return s


def _check_point(name: str, point) -> np.ndarray:
    """Return point as a float array of shape (3,), raising ValueError otherwise."""
    point = np.asarray(point, dtype=float)
    if point.shape != (3,) or not np.all(np.isfinite(point)):
        raise ValueError(f'{name} must be a finite 3-vector (m, world frame), got {point!r}')
    return point
