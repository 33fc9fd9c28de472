"""LQ optimal output feedback by steepest descent with Armijo step sizes (seed 001).

For the plant ``x' = A x + B u``, ``y = C x`` and the static output feedback
``u = -K_y y`` the closed loop is ``x' = (A - B K_y C) x`` (Eq. 29).  With the
initial state uniformly distributed on the unit sphere (``E{x0 x0'} = U/n``,
Eq. 27) the expected quadratic cost is

    J(K_y) = trace(P) / n                                        (Eq. 36)

where ``P`` solves the Lyapunov equation (Eq. 38)

    (A - B K_y C)' P + P (A - B K_y C) + C' Q_y C + C' K_y' R K_y C = 0.

With ``L`` from the dual Lyapunov equation (Eq. 39)

    (A - B K_y C) L + L (A - B K_y C)' + U = 0

the gradient is (Eq. 37, Levine & Athans 1970)

    dJ/dK_y = (2/n) (R K_y C - B' P) L C'.

The seed prints Eq. 37 without the ``1/n``; it belongs to ``J = trace(P)/n``
and only rescales the step size.  The search is steepest descent with the
Armijo rule of Eqs. 41-45: a step ``a`` is accepted when

    J(K - a g) - J(K) < -(a/2) <g, g>

after which ``a`` grows by ``zeta >= 1``; otherwise ``K`` is kept and ``a``
shrinks by ``xi < 1``.  It stops when ``||g|| < eps`` (Eq. 40, Frobenius norm).
A candidate gain that destabilises the loop has ``J = inf`` and is rejected
like any other failed step.  With ``C = I`` the optimum is the LQR gain.

Steepest descent judges a step by the *difference* of two values of ``J``; near
the optimum that difference drowns in rounding (``J`` stops decreasing
measurably at ``||g|| ~ 1e-7``).  The search therefore finishes with a **Newton
polish on the first-order condition** ``dJ/dK_y = 0``: the Hessian comes from the
exact directional derivative of Eq. 37 (two more Lyapunov equations per
direction, for ``dP`` and ``dL``), and a Newton step is accepted when it makes
``||g||`` smaller with the loop stable — no difference of ``J`` is used — so
``||g|| <= 1e-10 max(1, J)`` is reachable.  The polish starts when the Armijo
phase stalls, runs out of iterations, or has brought ``||g||`` below
``polish_from · max(1, J)``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from ..errors import SynthesisError


@dataclass(frozen=True)
class OutputFeedbackPlant:
    """``x' = A x + B u``, ``y = C x`` with output weight ``Q_y`` and control weight ``R``."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    Q_y: np.ndarray
    R: np.ndarray

    def __post_init__(self) -> None:
        A, B, C = (np.atleast_2d(np.asarray(m, float)) for m in (self.A, self.B, self.C))
        Q_y, R = (np.atleast_2d(np.asarray(m, float)) for m in (self.Q_y, self.R))
        n, m, p = A.shape[0], B.shape[1], C.shape[0]
        shapes = {"A": (A.shape, (n, n)), "B": (B.shape, (n, m)), "C": (C.shape, (p, n)),
                  "Q_y": (Q_y.shape, (p, p)), "R": (R.shape, (m, m))}
        for name, (got, want) in shapes.items():
            if got != want:
                raise SynthesisError(f"matrix {name} is {got[0]}x{got[1]}",
                                     expected=f"{want[0]}x{want[1]} for n={n} states, "
                                              f"m={m} inputs, p={p} outputs")
        if not np.allclose(Q_y, Q_y.T) or np.min(np.linalg.eigvalsh((Q_y + Q_y.T) / 2)) < -1e-12:
            raise SynthesisError("Q_y is not symmetric positive semidefinite",
                                 expected="a symmetric Q_y >= 0")
        if not np.allclose(R, R.T) or np.min(np.linalg.eigvalsh((R + R.T) / 2)) <= 0:
            raise SynthesisError("R is not symmetric positive definite",
                                 expected="a symmetric R > 0")
        for name, value in (("A", A), ("B", B), ("C", C), ("Q_y", Q_y), ("R", R)):
            object.__setattr__(self, name, value)

    @property
    def n(self) -> int:
        return self.A.shape[0]

    def closed_loop(self, K_y: np.ndarray) -> np.ndarray:
        """``A - B K_y C``."""
        return self.A - self.B @ K_y @ self.C


@dataclass(frozen=True)
class ArmijoSettings:
    """Step-size rule of seed 001 Eqs. 41-45 and the stopping rule of Eq. 40.

    Parameters
    ----------
    step:
        Initial step size ``a_0``.
    grow:
        ``zeta >= 1``: factor after an accepted step (Eq. 43).
    shrink:
        ``xi < 1``: factor after a rejected step (Eq. 45).
    sigma:
        Armijo constant; the seed uses 1/2 (Eq. 41).
    eps:
        Stop when the Frobenius norm of the gradient is below ``eps`` (Eq. 40).
    max_iter:
        Iterations (accepted plus rejected steps) before giving up.
    polish:
        Finish with Newton steps on ``dJ/dK_y = 0`` (accepted by the gradient norm).
    polish_from:
        Start the polish once ``||g|| <= polish_from · max(1, J)`` (or when the
        Armijo phase stops short of ``eps``).
    max_newton:
        Newton steps at most.
    """

    step: float = 1.0
    grow: float = 1.5
    shrink: float = 0.5
    sigma: float = 0.5
    eps: float = 1e-6
    max_iter: int = 20000
    polish: bool = True
    polish_from: float = 1e-6
    max_newton: int = 50

    def __post_init__(self) -> None:
        if not self.step > 0:
            raise SynthesisError(f"Armijo start step {self.step}", expected="a step > 0")
        if not self.grow >= 1:
            raise SynthesisError(f"Armijo growth factor zeta = {self.grow}", expected="zeta >= 1")
        if not 0 < self.shrink < 1:
            raise SynthesisError(f"Armijo shrink factor xi = {self.shrink}", expected="0 < xi < 1")
        if not 0 < self.sigma < 1:
            raise SynthesisError(f"Armijo constant sigma = {self.sigma}", expected="0 < sigma < 1")
        if not self.eps > 0:
            raise SynthesisError(f"gradient tolerance eps = {self.eps}", expected="eps > 0")
        if self.max_iter < 1:
            raise SynthesisError(f"max_iter = {self.max_iter}", expected="at least 1")
        if not 0 < self.polish_from < 1:
            raise SynthesisError(f"polish_from = {self.polish_from}", expected="0 < polish_from < 1")
        if self.max_newton < 0:
            raise SynthesisError(f"max_newton = {self.max_newton}", expected="at least 0")


@dataclass(frozen=True)
class CostEvaluation:
    """``J = trace(P)/n`` with the Lyapunov solutions it came from."""

    J: float
    P: np.ndarray
    L: np.ndarray
    gradient: np.ndarray


@dataclass
class ArmijoStep:
    """One iteration: the step tried, whether it was accepted, ``J`` after it."""

    iteration: int
    step: float
    accepted: bool
    J: float
    gradient_norm: float
    kind: str = "armijo"          # armijo | newton


@dataclass
class OutputFeedbackResult:
    """The optimised gain and the record of the search."""

    K_y: np.ndarray
    J: float
    P: np.ndarray
    L: np.ndarray
    gradient: np.ndarray
    converged: bool
    iterations: int
    reason: str
    history: list[ArmijoStep] = field(default_factory=list)

    @property
    def gradient_norm(self) -> float:
        return float(np.linalg.norm(self.gradient))

    def J_history(self) -> np.ndarray:
        """``J`` after every accepted Armijo step, starting with ``J(K_y0)``."""
        return np.array([h.J for h in self.history if h.accepted and h.kind == "armijo"])

    @property
    def newton_steps(self) -> list[ArmijoStep]:
        """The accepted steps of the Newton polish."""
        return [h for h in self.history if h.kind == "newton" and h.accepted]


def is_stable(A_cl: np.ndarray) -> bool:
    """All eigenvalues strictly in the left half plane."""
    return bool(np.all(np.linalg.eigvals(A_cl).real < 0))


def evaluate(plant: OutputFeedbackPlant, K_y: np.ndarray) -> CostEvaluation | None:
    """``J``, ``P``, ``L`` and ``dJ/dK_y`` at ``K_y``; ``None`` if the loop is unstable."""
    K_y = np.atleast_2d(np.asarray(K_y, float))
    A_cl = plant.closed_loop(K_y)
    if not is_stable(A_cl):
        return None
    n = plant.n
    C, B, R = plant.C, plant.B, plant.R
    Q = C.T @ plant.Q_y @ C + C.T @ K_y.T @ R @ K_y @ C                     # Eq. 33
    P = scipy.linalg.solve_continuous_lyapunov(A_cl.T, -Q)                  # Eq. 38
    L = scipy.linalg.solve_continuous_lyapunov(A_cl, -np.eye(n))            # Eq. 39
    P = (P + P.T) / 2
    L = (L + L.T) / 2
    gradient = (2.0 / n) * (R @ K_y @ C - B.T @ P) @ L @ C.T               # Eq. 37
    return CostEvaluation(J=float(np.trace(P)) / n, P=P, L=L, gradient=gradient)


def gradient_derivative(plant: OutputFeedbackPlant, K_y: np.ndarray, ev: CostEvaluation,
                        E: np.ndarray) -> np.ndarray:
    """The exact derivative of ``dJ/dK_y`` (Eq. 37) at ``K_y`` in the direction ``E``.

    With ``A_cl = A - B K C`` and ``dA = -B E C``, differentiating Eqs. 38 and 39 gives
    ``A_cl' dP + dP A_cl + dA' P + P dA + C'(E' R K + K' R E)C = 0`` and
    ``A_cl dL + dL A_cl' + dA L + L dA' = 0``; then
    ``dg = (2/n) [(R E C - B' dP) L C' + (R K C - B' P) dL C']``."""
    A_cl = plant.closed_loop(K_y)
    B, C, R = plant.B, plant.C, plant.R
    dA = -B @ E @ C
    rhs_P = dA.T @ ev.P + ev.P @ dA + C.T @ (E.T @ R @ K_y + K_y.T @ R @ E) @ C
    dP = scipy.linalg.solve_continuous_lyapunov(A_cl.T, -rhs_P)
    dL = scipy.linalg.solve_continuous_lyapunov(A_cl, -(dA @ ev.L + ev.L @ dA.T))
    return (2.0 / plant.n) * ((R @ E @ C - B.T @ dP) @ ev.L @ C.T + (R @ K_y @ C - B.T @ ev.P) @ dL @ C.T)


def hessian(plant: OutputFeedbackPlant, K_y: np.ndarray, ev: CostEvaluation) -> np.ndarray:
    """``d vec(g) / d vec(K_y)`` (row-major), one exact directional derivative per gain."""
    m, p = K_y.shape
    H = np.zeros((m * p, m * p))
    for j in range(m * p):
        E = np.zeros((m, p))
        E.flat[j] = 1.0
        H[:, j] = gradient_derivative(plant, K_y, ev, E).ravel()
    return (H + H.T) / 2


def _newton_polish(plant: OutputFeedbackPlant, K: np.ndarray, current: CostEvaluation,
                   settings: ArmijoSettings, history: list[ArmijoStep],
                   iteration: int) -> tuple[np.ndarray, CostEvaluation, str, bool, int]:
    """Newton steps on ``g(K) = 0``, each accepted when ``||g||`` falls and the loop is stable."""
    for _ in range(settings.max_newton):
        g = current.gradient
        g_norm = float(np.linalg.norm(g))
        if g_norm < settings.eps:
            return K, current, "gradient norm below eps (Newton polish)", True, iteration
        H = hessian(plant, K, current)
        if float(np.min(np.linalg.eigvalsh(H))) <= 0.0:
            return (K, current, f"the Hessian is not positive definite at |dJ/dK_y| = {g_norm:.3g}: not "
                    f"near a minimum, no Newton polish", False, iteration)
        delta = np.linalg.solve(H, -g.ravel()).reshape(K.shape)
        J_cap = current.J + 1e-12 * max(1.0, abs(current.J))   # J may not rise beyond rounding
        t, accepted = 1.0, False
        for _ in range(30):
            iteration += 1
            cand_K = K + t * delta
            cand = evaluate(plant, cand_K)
            if cand is not None and float(np.linalg.norm(cand.gradient)) < g_norm and cand.J <= J_cap:
                K, current, accepted = cand_K, cand, True
                history.append(ArmijoStep(iteration, t, True, cand.J, float(np.linalg.norm(cand.gradient)),
                                          "newton"))
                break
            history.append(ArmijoStep(iteration, t, False, current.J, g_norm, "newton"))
            t *= 0.5
        if not accepted:
            return (K, current, f"the Newton polish cannot lower |dJ/dK_y| = {g_norm:.3g} further "
                    f"(rounding in the Lyapunov solutions) before it met eps", False, iteration)
    if float(np.linalg.norm(current.gradient)) < settings.eps:
        return K, current, "gradient norm below eps (Newton polish)", True, iteration
    return K, current, f"{settings.max_newton} Newton steps did not meet eps", False, iteration


def optimise_output_feedback(plant: OutputFeedbackPlant, K_y0: np.ndarray,
                             settings: ArmijoSettings = ArmijoSettings()) -> OutputFeedbackResult:
    """Minimise ``trace(P)/n`` over ``K_y`` from the stabilising start gain ``K_y0``.

    Raises
    ------
    SynthesisError
        ``K_y0`` has the wrong shape or does not stabilise ``A - B K_y0 C``.
    """
    K = np.atleast_2d(np.asarray(K_y0, float)).copy()
    m, p = plant.B.shape[1], plant.C.shape[0]
    if K.shape != (m, p):
        raise SynthesisError(f"start gain K_y0 is {K.shape[0]}x{K.shape[1]}",
                             expected=f"{m}x{p} (inputs x outputs)")
    current = evaluate(plant, K)
    if current is None:
        worst = np.max(np.linalg.eigvals(plant.closed_loop(K)).real)
        raise SynthesisError(
            f"start gain K_y0 does not stabilise A - B K_y0 C (largest eigenvalue real part "
            f"{worst:.6g})", expected="a start gain with every closed-loop eigenvalue in the "
                                      "left half plane (seed 001 Eq. 29)")
    step = settings.step
    history = [ArmijoStep(0, 0.0, True, current.J, float(np.linalg.norm(current.gradient)))]
    reason = "iteration limit reached"
    converged = False
    iteration = 0
    while iteration < settings.max_iter:
        g = current.gradient
        g_norm2 = float(np.sum(g * g))
        if np.sqrt(g_norm2) < settings.eps:
            converged, reason = True, "gradient norm below eps"
            break
        if step * np.sqrt(g_norm2) < 1e-15 * max(1.0, float(np.linalg.norm(K))):
            reason = "J no longer decreases measurably (rounding) before the gradient met eps"
            break
        if settings.polish and np.sqrt(g_norm2) <= settings.polish_from * max(1.0, abs(current.J)) \
                and settings.eps < settings.polish_from * max(1.0, abs(current.J)):
            reason = "polish"
            break
        iteration += 1
        candidate_K = K - step * g                                             # Eq. 42
        candidate = evaluate(plant, candidate_K)
        accepted = (candidate is not None and
                    candidate.J - current.J < -settings.sigma * step * g_norm2)  # Eq. 41
        if accepted:
            K, current = candidate_K, candidate
            history.append(ArmijoStep(iteration, step, True, current.J,
                                      float(np.linalg.norm(current.gradient))))
            step *= settings.grow                                              # Eq. 43
        else:
            history.append(ArmijoStep(iteration, step, False, current.J,
                                      float(np.linalg.norm(current.gradient))))
            step *= settings.shrink                                            # Eqs. 44, 45
    else:
        if np.linalg.norm(current.gradient) < settings.eps:
            converged, reason = True, "gradient norm below eps"
    if not converged and settings.polish:
        K, current, reason, converged, iteration = _newton_polish(plant, K, current, settings, history,
                                                                  iteration)
    return OutputFeedbackResult(K_y=K, J=current.J, P=current.P, L=current.L,
                                gradient=current.gradient, converged=converged,
                                iterations=iteration, reason=reason, history=history)


def lqr_gain(A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray) -> np.ndarray:
    """State-feedback LQR gain ``R^-1 B' P`` from the algebraic Riccati equation (reference)."""
    P = scipy.linalg.solve_continuous_are(A, B, Q, R)
    return np.linalg.solve(R, B.T @ P)


def result_document(result: OutputFeedbackResult, plant: OutputFeedbackPlant, inputs: list[str],
                    outputs: list[str], weights_note: str) -> dict:
    """The optimisation's result as the ``synth outfb`` JSON gives it: the gain, J and the
    descent's history, the closed-loop eigenvalues and the weights it was optimised for."""
    eig = np.linalg.eigvals(plant.closed_loop(result.K_y))
    return {"K_y": result.K_y, "J": result.J, "gradient_norm": result.gradient_norm,
            "converged": result.converged, "reason": result.reason,
            "iterations": result.iterations,
            "accepted_steps": int(sum(h.accepted for h in result.history if h.kind == "armijo")) - 1,
            "newton_steps": len(result.newton_steps),
            "gradient_norm_history": [h.gradient_norm for h in result.history if h.accepted],
            "closed_loop_eigenvalues": {"real": eig.real, "imag": eig.imag},
            "Q_y": plant.Q_y, "R": plant.R, "weights": weights_note,
            "inputs": inputs, "outputs": outputs,
            "J_history": result.J_history(),
            "step_history": [h.step for h in result.history[1:]]}
