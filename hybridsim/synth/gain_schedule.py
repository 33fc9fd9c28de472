"""Gain-schedule synthesis by equating characteristic-equation coefficients (seed 000 §4.3).

At every point of a coefficient table of a linear time-varying airframe the
feedback gains that give the requested closed-loop roots are computed (the
"Synthesis" program of the seed); the schedule is verified by the closed-loop
eigenvalues at every point and written as DAC tables for the optimiser.

Longitudinal set (Eqs. 4.3-1 to 4.3-14), states ``(alpha, q)``::

    alpha' = Z_alpha alpha + Z_q q + Z_delta delta
    q'     = M_alpha alpha + M_q q + M_delta delta
    delta  = -K_alpha alpha - K_q q                                   (4.3-6)

The closed-loop characteristic equation ``s^2 + (a1 K_alpha + a2 K_q + a3) s +
(b1 K_alpha + b2 K_q + b3)`` is *linear* in the gains (the bilinear terms
cancel), so equating it with ``s^2 + 2 zeta_sp omega_sp s + omega_sp^2``
(4.3-9) gives two linear equations (4.3-11, 4.3-12) solved by Cramer's rule
(4.3-13, 4.3-14)::

    a1 = Z_delta, a2 = M_delta, a3 = -(Z_alpha + M_q)
    b1 = Z_q M_delta - Z_delta M_q, b2 = Z_delta M_alpha - Z_alpha M_delta,
    b3 = Z_alpha M_q - Z_q M_alpha

Lateral set (Eqs. 4.3-15 to 4.3-39), states ``(beta, p, r, phi)``, a roll
effector ``a`` (aileron, or the roll jets) and a yaw effector ``r`` (rudder, or
the yaw jets)::

    beta' = Y_beta beta + Y_p p + Y_r r + Y_phi phi + Y_da da + Y_dr dr
    p'    = L_beta beta + L_p p + L_r r            + L_da da + L_dr dr
    r'    = N_beta beta + N_p p + N_r r            + N_da da + N_dr dr
    phi'  = p
    da = -(K_beta_a beta + K_p_a p + K_phi_a phi)                     (4.3-15)
    dr = -(K_beta_r beta + K_r_r r + K_phi_r phi)                     (4.3-16)

(at a nominal angle of attack ``alpha0``: ``Y_p = sin alpha0``, ``Y_r = -cos alpha0``,
``Y_phi = g/V``).  In the seed's names ``K_beta_* = K_VI*``, ``K_p_a = K_RA``,
``K_r_r = K_RR``, ``K_phi_* = K_D*``.  The requested roots are the Dutch roll
``(zeta_dr, omega_dr)`` and the spiral and roll-subsidence time constants::

    (s + 1/T_s)(s + 1/T_r)(s^2 + 2 zeta_dr omega_dr s + omega_dr^2)
        = s^4 + A3 s^3 + A2 s^2 + A1 s + A0                          (4.3-22 .. 35)

Six gains but four coefficient equations: two additional conditions must be
supplied (seed after 4.3-23).  Here they fix two gains of one surface
(default ``K_beta_r = K_phi_r = 0``: a yaw damper on the rudder), which leaves
one gain ``t`` of that surface and the three gains ``z`` of the other.  For a
fixed ``t`` the coefficients are affine in ``z`` (rank-2 update, the products
of gains on the same surface vanish), so the ``A3``, ``A1`` and ``A0``
equations give ``z(t)`` by Cramer's rule and the remaining ``A2`` equation,
cleared of its denominator, is a polynomial in ``t`` of degree <= 4 (the
seed's Eq. 4.3-36 in ``K_DR``).  Following the seed, complex roots are
discarded (only real gains are realisable) and each real root's gain set is
substituted into the unused ``A2`` coefficient expression (4.3-29); the sets
whose ``A2`` is closest to the requested value (4.3-33) are kept - this
removes roots brought in by clearing the denominator.  When several exact
sets remain, the one nearest the previous table point's gains is taken (at
the first point: the smallest gains), which keeps the schedule continuous.
Every solution is polished by Newton's method on all four equations and
verified by the closed-loop eigenvalues.

The same synthesis is run for every *effector set* (``aero``: elevon, aileron,
rudder; ``aps``: the linearised jets of Eqs. 4.2-15 to 4.2-17, whose
effectiveness is scaled to the same maxima as the surfaces).

Output (the coefficient-table file the tape builder accepts as DAC tables)::

    kind: coefficient_tables
    time: [t0, t1, ...]
    columns: {K_alpha: [...], K_q: [...], K_alpha_aps: [...], ...}
    source: synth gains
    requested: {zeta_sp: ..., omega_sp: ..., zeta_dr: ..., ...}

and a CSV with header ``t,K_alpha,K_q,...``.  Gains of the set ``aero`` have
bare names; other sets append ``_<set>``.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
from numpy.polynomial import Polynomial
from scipy.optimize import linear_sum_assignment

from ..errors import SynthesisError

LONGITUDINAL_COEFFICIENTS = ("Z_alpha", "Z_q", "M_alpha", "M_q")
LONGITUDINAL_EFFECTOR = ("Z_delta", "M_delta")
LONGITUDINAL_GAINS = ("K_alpha", "K_q")
LONGITUDINAL_REQUESTED = ("zeta_sp", "omega_sp")

LATERAL_COEFFICIENTS = ("Y_beta", "Y_p", "Y_r", "Y_phi", "L_beta", "L_p", "L_r",
                        "N_beta", "N_p", "N_r")
LATERAL_EFFECTOR = ("Y_da", "L_da", "N_da", "Y_dr", "L_dr", "N_dr")
LATERAL_GAINS = ("K_beta_a", "K_p_a", "K_phi_a", "K_beta_r", "K_r_r", "K_phi_r")
LATERAL_REQUESTED = ("zeta_dr", "omega_dr", "T_spiral", "T_roll")
DEFAULT_LATERAL_FIXED = {"K_beta_r": 0.0, "K_phi_r": 0.0}

#: (row of B/K, state column) of each lateral gain; rows: 0 roll effector, 1 yaw effector.
_LATERAL_GAIN_PLACE = {"K_beta_a": (0, 0), "K_p_a": (0, 1), "K_phi_a": (0, 3),
                       "K_beta_r": (1, 0), "K_r_r": (1, 2), "K_phi_r": (1, 3)}
EIGENVALUE_TOLERANCE = 1e-6


# --------------------------------------------------------------------------- helpers

def characteristic_polynomial(M: np.ndarray) -> np.ndarray:
    """Coefficients ``[1, c1, ..., cn]`` of ``det(sI - M)`` by Faddeev-LeVerrier.

    Exact polynomial arithmetic in the matrix entries (no eigenvalue solver),
    so coefficients that are affine in a gain stay affine to rounding.
    """
    n = M.shape[0]
    coeffs = [1.0]
    N = np.eye(n)
    for k in range(1, n + 1):
        MN = M @ N
        c = -np.trace(MN) / k
        coeffs.append(c)
        N = MN + c * np.eye(n)
    return np.array(coeffs)


def match_eigenvalues(achieved: np.ndarray, requested: np.ndarray) -> float:
    """Largest distance between achieved and requested roots after optimal pairing."""
    cost = np.abs(np.asarray(achieved)[:, None] - np.asarray(requested)[None, :])
    rows, cols = linear_sum_assignment(cost)
    return float(np.max(cost[rows, cols]))


# --------------------------------------------------------------------------- longitudinal

def longitudinal_matrices(coefficients: Mapping[str, float],
                          effector: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """``A`` (2x2) and ``B`` (2x1) of the short-period set in ``(alpha, q)``."""
    c, e = coefficients, effector
    A = np.array([[c["Z_alpha"], c["Z_q"]], [c["M_alpha"], c["M_q"]]], float)
    B = np.array([[e["Z_delta"]], [e["M_delta"]]], float)
    return A, B


def short_period_roots(zeta: float, omega: float) -> np.ndarray:
    """Roots of ``s^2 + 2 zeta omega s + omega^2``."""
    return np.roots([1.0, 2 * zeta * omega, omega ** 2])


def synthesize_longitudinal(coefficients: Mapping[str, float], effector: Mapping[str, float],
                            zeta_sp: float, omega_sp: float) -> dict[str, float]:
    """``K_alpha``, ``K_q`` for the requested short period (seed Eqs. 4.3-11 to 4.3-14)."""
    c, e = coefficients, effector
    Za, Zq, Ma, Mq = c["Z_alpha"], c["Z_q"], c["M_alpha"], c["M_q"]
    Zd, Md = e["Z_delta"], e["M_delta"]
    a1, a2, a3 = Zd, Md, -(Za + Mq)
    b1, b2, b3 = Zq * Md - Zd * Mq, Zd * Ma - Za * Md, Za * Mq - Zq * Ma
    det = a1 * b2 - a2 * b1
    scale = (abs(a1) + abs(a2)) * (abs(b1) + abs(b2))
    if scale == 0 or abs(det) <= 1e-12 * scale:
        raise SynthesisError("the short-period roots cannot be placed: the effector has no "
                             "independent authority on damping and frequency "
                             f"(a1 b2 - a2 b1 = {det:.3g})",
                             expected="a control effectiveness M_delta (or Z_delta) != 0")
    r1 = 2 * zeta_sp * omega_sp - a3
    r2 = omega_sp ** 2 - b3
    return {"K_alpha": (r1 * b2 - a2 * r2) / det, "K_q": (a1 * r2 - r1 * b1) / det}


# --------------------------------------------------------------------------- lateral

def lateral_matrices(coefficients: Mapping[str, float],
                     effector: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """``A`` (4x4) and ``B`` (4x2) of the lateral set in ``(beta, p, r, phi)``."""
    c, e = coefficients, effector
    A = np.array([[c["Y_beta"], c["Y_p"], c["Y_r"], c["Y_phi"]],
                  [c["L_beta"], c["L_p"], c["L_r"], 0.0],
                  [c["N_beta"], c["N_p"], c["N_r"], 0.0],
                  [0.0, 1.0, 0.0, 0.0]], float)
    B = np.array([[e["Y_da"], e["Y_dr"]], [e["L_da"], e["L_dr"]],
                  [e["N_da"], e["N_dr"]], [0.0, 0.0]], float)
    return A, B


def lateral_gain_matrix(gains: Mapping[str, float]) -> np.ndarray:
    """The 2x4 feedback matrix ``K`` of ``(da, dr) = -K (beta, p, r, phi)``."""
    K = np.zeros((2, 4))
    for name, (row, col) in _LATERAL_GAIN_PLACE.items():
        K[row, col] = gains.get(name, 0.0)
    return K


def lateral_requested_roots(zeta_dr: float, omega_dr: float, T_spiral: float,
                            T_roll: float) -> np.ndarray:
    """Dutch roll pair, spiral root ``-1/T_s`` and roll-subsidence root ``-1/T_r``."""
    if T_spiral == 0 or T_roll == 0:
        raise SynthesisError("a requested lateral time constant is zero",
                             expected="T_spiral != 0 and T_roll != 0")
    return np.concatenate([np.roots([1.0, 2 * zeta_dr * omega_dr, omega_dr ** 2]),
                           [-1.0 / T_spiral, -1.0 / T_roll]])


def _check_fixed(fixed: Mapping[str, float]) -> tuple[int, str, list[str]]:
    """Validate the two side conditions; return (fixed row, its free gain, the other row's gains)."""
    names = list(fixed)
    unknown = [n for n in names if n not in _LATERAL_GAIN_PLACE]
    if unknown:
        raise SynthesisError(f"side condition on unknown gain '{unknown[0]}'",
                             expected="gains from " + ", ".join(LATERAL_GAINS))
    rows = {_LATERAL_GAIN_PLACE[n][0] for n in names}
    if len(names) != 2 or len(rows) != 1:
        raise SynthesisError("the lateral side conditions must fix exactly two gains of the "
                             f"same effector, got {names}",
                             expected="e.g. {K_beta_r: 0, K_phi_r: 0} or "
                                      "{K_beta_a: 0, K_phi_a: 0}")
    row = rows.pop()
    same = [n for n, (r, _) in _LATERAL_GAIN_PLACE.items() if r == row and n not in fixed]
    other = [n for n, (r, _) in _LATERAL_GAIN_PLACE.items() if r != row]
    return row, same[0], other


@dataclass
class LateralCandidate:
    """One real root of the reduction polynomial and the gain set it gives."""

    gains: dict[str, float]
    a2_residual: float


def _affine_poly(f0: np.ndarray, f1: np.ndarray) -> list[Polynomial]:
    """Polynomials in t through the values at t = 0 and t = 1 (exact for affine functions)."""
    return [Polynomial([a, b - a]) for a, b in zip(np.ravel(f0), np.ravel(f1))]


def _det3(M: list[list[Polynomial]]) -> Polynomial:
    return (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1])
            - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
            + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]))


def _adj3(M: list[list[Polynomial]]) -> list[list[Polynomial]]:
    """Adjugate (transposed cofactor matrix) of a 3x3 polynomial matrix."""
    def minor(i: int, j: int) -> Polynomial:
        r = [k for k in range(3) if k != i]
        c = [k for k in range(3) if k != j]
        return M[r[0]][c[0]] * M[r[1]][c[1]] - M[r[0]][c[1]] * M[r[1]][c[0]]
    return [[minor(j, i) * (-1) ** (i + j) for j in range(3)] for i in range(3)]


def _coefficients(A: np.ndarray, B: np.ndarray, gains: Mapping[str, float]) -> np.ndarray:
    return characteristic_polynomial(A - B @ lateral_gain_matrix(gains))[1:]


def _newton_polish(A: np.ndarray, B: np.ndarray, gains: dict[str, float], free: list[str],
                   target: np.ndarray, iterations: int = 8) -> dict[str, float]:
    """Newton's method on all four coefficient equations in the four free gains."""
    g = dict(gains)
    for _ in range(iterations):
        f = _coefficients(A, B, g) - target
        J = np.empty((4, 4))
        for j, name in enumerate(free):
            h = 1e-7 * (1.0 + abs(g[name]))
            gp = dict(g)
            gp[name] += h
            J[:, j] = (_coefficients(A, B, gp) - target - f) / h
        try:
            delta = np.linalg.solve(J, -f)
        except np.linalg.LinAlgError:
            break
        for j, name in enumerate(free):
            g[name] += float(delta[j])
        if np.max(np.abs(delta)) < 1e-14 * (1 + max(abs(g[n]) for n in free)):
            break
    return g


def lateral_candidates(A: np.ndarray, B: np.ndarray, target: np.ndarray,
                       fixed: Mapping[str, float]) -> list[LateralCandidate]:
    """All real gain sets of the reduction, each with its ``A2`` residual (seed 4.3-36 ff.)."""
    _row, t_name, z_names = _check_fixed(fixed)
    base = {n: 0.0 for n in LATERAL_GAINS}
    base.update({k: float(v) for k, v in fixed.items()})

    def coeffs(t: float, z: Sequence[float]) -> np.ndarray:
        g = dict(base)
        g[t_name] = t
        g.update(zip(z_names, z))
        return _coefficients(A, B, g)

    zero = np.zeros(3)
    c0 = _affine_poly(coeffs(0.0, zero), coeffs(1.0, zero))
    Jcols = []
    for i in range(3):
        e = np.zeros(3)
        e[i] = 1.0
        Jcols.append(_affine_poly(coeffs(0.0, e) - coeffs(0.0, zero),
                                  coeffs(1.0, e) - coeffs(1.0, zero)))
    solve_rows, check_row = (0, 2, 3), 1          # A3, A1, A0 solve; A2 checks
    M = [[Jcols[j][i] for j in range(3)] for i in solve_rows]
    rhs = [Polynomial([target[i]]) - c0[i] for i in solve_rows]
    det = _det3(M)
    adj = _adj3(M)
    num = [sum((adj[i][k] * rhs[k] for k in range(3)), Polynomial([0.0])) for i in range(3)]
    p = det * (c0[check_row] - Polynomial([target[check_row]]))
    for i in range(3):
        p = p + Jcols[i][check_row] * num[i]
    p = p.trim(tol=0.0)
    scale = max(np.max(np.abs(p.coef)), 1e-300)
    coef = np.where(np.abs(p.coef) < 1e-13 * scale, 0.0, p.coef)
    p = Polynomial(coef).trim()
    if p.degree() < 1:
        if abs(p.coef[0]) <= 1e-12 * scale and np.max(np.abs(p.coef)) == 0.0:
            raise SynthesisError("the requested lateral roots are met by a continuum of gains",
                                 expected="side conditions that fix the gains uniquely")
        return []
    roots = p.roots()
    candidates: list[LateralCandidate] = []
    target_scale = 1.0 + abs(target[check_row])
    for root in roots:
        if abs(root.imag) > 1e-8 * (1.0 + abs(root.real)):
            continue                                   # complex roots are not realisable
        t = float(root.real)
        Mt = np.array([[M[i][j](t) for j in range(3)] for i in range(3)])
        bt = np.array([r(t) for r in rhs])
        if np.linalg.cond(Mt) > 1e12:
            continue
        z = np.linalg.solve(Mt, bt)
        g = dict(base)
        g[t_name] = t
        g.update(zip(z_names, map(float, z)))
        g = _newton_polish(A, B, g, [t_name] + z_names, target)
        residual = abs(_coefficients(A, B, g)[check_row] - target[check_row]) / target_scale
        candidates.append(LateralCandidate(g, float(residual)))
    return candidates


def select_lateral(candidates: Sequence[LateralCandidate],
                   previous: Mapping[str, float] | None, tol: float = 1e-8) -> LateralCandidate:
    """The seed's rule (least ``A2`` residual), then continuity with the previous point."""
    if not candidates:
        raise SynthesisError("no real gain set gives the requested lateral roots (every root "
                             "of the reduction polynomial is complex)",
                             expected="requested Dutch roll, spiral and roll roots reachable "
                                      "with real gains, or other side conditions")
    best = min(c.a2_residual for c in candidates)
    exact = [c for c in candidates if c.a2_residual <= max(tol, 10 * best)]

    def distance(c: LateralCandidate) -> float:
        if previous is None:
            return float(np.sqrt(sum(v * v for v in c.gains.values())))
        return float(np.sqrt(sum((c.gains[k] - previous.get(k, 0.0)) ** 2 for k in c.gains)))
    return min(exact, key=distance)


def synthesize_lateral(coefficients: Mapping[str, float], effector: Mapping[str, float],
                       zeta_dr: float, omega_dr: float, T_spiral: float, T_roll: float,
                       fixed: Mapping[str, float] | None = None,
                       previous: Mapping[str, float] | None = None) -> dict[str, float]:
    """The six lateral gains for the requested Dutch roll, spiral and roll subsidence."""
    A, B = lateral_matrices(coefficients, effector)
    roots = lateral_requested_roots(zeta_dr, omega_dr, T_spiral, T_roll)
    target = np.real(np.poly(roots))[1:]
    cands = lateral_candidates(A, B, target, DEFAULT_LATERAL_FIXED if fixed is None else fixed)
    return dict(select_lateral(cands, previous).gains)


# --------------------------------------------------------------------------- schedules

@dataclass
class AxisTables:
    """Coefficient tables of one axis: plant columns and, per effector set, its columns."""

    coefficients: dict[str, np.ndarray]
    effectors: dict[str, dict[str, np.ndarray]]
    requested: dict[str, np.ndarray]
    fixed: dict[str, dict[str, float]] = field(default_factory=dict)


@dataclass
class GainSchedule:
    """Gains at every table point and the check of every point's closed-loop roots."""

    time: np.ndarray
    columns: dict[str, np.ndarray]
    requested: dict[str, object]
    eigen_error: dict[str, np.ndarray]
    candidates: dict[str, np.ndarray]

    @property
    def max_eigen_error(self) -> float:
        return max((float(np.max(v)) for v in self.eigen_error.values()), default=0.0)


def gain_column(gain: str, effector_set: str) -> str:
    """Column name of a gain in the schedule: bare for ``aero``, ``<gain>_<set>`` otherwise."""
    return gain if effector_set == "aero" else f"{gain}_{effector_set}"


def _row(table: Mapping[str, np.ndarray], k: int) -> dict[str, float]:
    return {name: float(col[k]) for name, col in table.items()}


def _finite(K: np.ndarray, where: str) -> None:
    """Gains that are numbers (absurd requested roots or coefficients give inf/NaN)."""
    if not np.all(np.isfinite(K)):
        raise SynthesisError(f"{where}: the gains are not finite ({K.ravel().tolist()})",
                             expected="requested roots and coefficients of a plausible size")


def synthesize_schedule(time: np.ndarray, longitudinal: AxisTables | None,
                        lateral: AxisTables | None,
                        tolerance: float = EIGENVALUE_TOLERANCE) -> GainSchedule:
    """Synthesise every axis and effector set at every table point, and verify the roots.

    Raises
    ------
    SynthesisError
        At the first point where the gains cannot be found or the closed-loop
        roots miss the requested ones by more than ``tolerance``; the message
        names the axis, the effector set and the table time.
    """
    time = np.asarray(time, float)
    columns: dict[str, np.ndarray] = {}
    eigen_error: dict[str, np.ndarray] = {}
    candidates: dict[str, np.ndarray] = {}
    requested: dict[str, object] = {}
    if longitudinal is not None:
        for name in LONGITUDINAL_REQUESTED:
            requested[name] = _requested_summary(longitudinal.requested[name])
        for eset, eff in longitudinal.effectors.items():
            ka, kq, err = (np.empty(time.size) for _ in range(3))
            for k, tk in enumerate(time):
                c, e = _row(longitudinal.coefficients, k), _row(eff, k)
                z, w = (float(longitudinal.requested[n][k]) for n in LONGITUDINAL_REQUESTED)
                where = f"longitudinal '{eset}' gains at t = {tk:g} s"
                try:
                    g = synthesize_longitudinal(c, e, z, w)
                except SynthesisError as exc:
                    raise SynthesisError(f"{where}: {exc.message}", expected=exc.expected) from None
                except (np.linalg.LinAlgError, FloatingPointError, OverflowError) as exc:
                    raise SynthesisError(f"{where}: cannot be computed ({exc})",
                                         expected="requested roots and coefficients of a plausible size") from None
                A, B = longitudinal_matrices(c, e)
                K = np.array([[g["K_alpha"], g["K_q"]]])
                _finite(K, where)
                err[k] = match_eigenvalues(np.linalg.eigvals(A - B @ K), short_period_roots(z, w))
                _verify(err[k], tolerance, where)
                ka[k], kq[k] = g["K_alpha"], g["K_q"]
            columns[gain_column("K_alpha", eset)] = ka
            columns[gain_column("K_q", eset)] = kq
            eigen_error[f"longitudinal/{eset}"] = err
            candidates[f"longitudinal/{eset}"] = np.ones(time.size, int)
    if lateral is not None:
        for name in LATERAL_REQUESTED:
            requested[name] = _requested_summary(lateral.requested[name])
        for eset, eff in lateral.effectors.items():
            fixed = lateral.fixed.get(eset, DEFAULT_LATERAL_FIXED)
            requested[f"side_conditions_{eset}"] = dict(fixed)
            out = {g: np.empty(time.size) for g in LATERAL_GAINS}
            err = np.empty(time.size)
            ncand = np.empty(time.size, int)
            previous = None
            for k, tk in enumerate(time):
                c, e = _row(lateral.coefficients, k), _row(eff, k)
                req = [float(lateral.requested[n][k]) for n in LATERAL_REQUESTED]
                where = f"lateral '{eset}' gains at t = {tk:g} s"
                try:
                    A, B = lateral_matrices(c, e)
                    roots = lateral_requested_roots(*req)
                    target = np.real(np.poly(roots))[1:]
                    cands = lateral_candidates(A, B, target, fixed)
                    chosen = select_lateral(cands, previous)
                except SynthesisError as exc:
                    raise SynthesisError(f"{where}: {exc.message}", expected=exc.expected) from None
                except (np.linalg.LinAlgError, FloatingPointError, OverflowError) as exc:
                    raise SynthesisError(f"{where}: cannot be computed ({exc})",
                                         expected="requested roots and coefficients of a plausible size") from None
                g = chosen.gains
                _finite(lateral_gain_matrix(g), where)
                err[k] = match_eigenvalues(np.linalg.eigvals(A - B @ lateral_gain_matrix(g)), roots)
                _verify(err[k], tolerance, where)
                ncand[k] = len(cands)
                for name in LATERAL_GAINS:
                    out[name][k] = g[name]
                previous = g
            for name in LATERAL_GAINS:
                columns[gain_column(name, eset)] = out[name]
            eigen_error[f"lateral/{eset}"] = err
            candidates[f"lateral/{eset}"] = ncand
    if not columns:
        raise SynthesisError("nothing to synthesise", expected="a 'longitudinal' or 'lateral' "
                                                                "section with at least one effector set")
    return GainSchedule(time=time, columns=columns, requested=requested,
                        eigen_error=eigen_error, candidates=candidates)


def _requested_summary(values: np.ndarray) -> object:
    values = np.asarray(values, float)
    if np.all(values == values[0]):
        return float(values[0])
    return [float(v) for v in values]


def _verify(error: float, tolerance: float, where: str) -> None:
    if not error <= tolerance:
        raise SynthesisError(f"{where}: closed-loop roots miss the requested ones by {error:.3g}",
                             expected=f"agreement within {tolerance:g}")


def schedule_document(schedule: GainSchedule) -> dict:
    """The coefficient-table document (see the module docstring) as plain Python data."""
    return {"kind": "coefficient_tables",
            "time": [float(t) for t in schedule.time],
            "columns": {name: [float(v) for v in col] for name, col in schedule.columns.items()},
            "source": "synth gains",
            "requested": schedule.requested}


def write_schedule(schedule: GainSchedule, yaml_path: str | Path | None,
                   csv_path: str | Path | None) -> list[Path]:
    """Write the schedule as a coefficient-table YAML file and/or a CSV (each whole or not at all)."""
    import yaml

    from ..report.files import write_csv, write_text
    written = []
    if yaml_path is not None:
        text = ("# gain schedule from `hybridsim synth gains`: DAC tables, optimiser start guesses\n"
                + yaml.safe_dump(schedule_document(schedule), sort_keys=False,
                                 default_flow_style=None, width=100))
        written.append(write_text(yaml_path, text))
    if csv_path is not None:
        names = list(schedule.columns)
        written.append(write_csv(csv_path, ["t"] + names,
                                 [schedule.time] + [schedule.columns[n] for n in names]))
    return written
