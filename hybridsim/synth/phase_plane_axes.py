"""Reaction-jet switching on the three coupled rotational axes (seed 000 Fig. 6.2-1,
Eqs. 4.1-4 to 4.1-6): roll and yaw coupled through the product of inertia I_xz.

Small attitude errors: the body rates are the error rates and the rigid body obeys
``I ω̇ = L`` with ``I = [[I_x, 0, -I_xz], [0, I_y, 0], [-I_xz, 0, I_z]]``.  Each axis has
its own switching logic (:class:`~hybridsim.synth.phase_plane.PhasePlaneDesign`, designed
on its principal inertia: level ``a_i = L_i / I_ii``), its jets fire through the common
valve delay, and a roll firing also accelerates yaw (and the other way round).  With
compensation the logic of every axis sees the state predicted one delay ahead from the
*coupled* accelerations of the commands already in flight.

Propellant per axis: ``W_i = ∫ |L_i| dt / (l_i · Isp)`` (the seed's §6.2 expression), in
the weight unit of the torques over the lever arms.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import SynthesisError
from .phase_plane import JetController, PhasePlaneDesign, _Relay, firings, LARGEST_STATE, runaway_run

AXES = ("x", "y", "z")     # roll, pitch, yaw
AXIS_NAMES = {"x": "roll", "y": "pitch", "z": "yaw"}


def inertia_matrix(ix: float, iy: float, iz: float, ixz: float) -> np.ndarray:
    """The body inertia matrix of a vehicle symmetric about its x-z plane."""
    if not (ix > 0 and iy > 0 and iz > 0) or ixz * ixz >= ix * iz:
        raise SynthesisError(f"inertias I_x={ix:g}, I_y={iy:g}, I_z={iz:g}, I_xz={ixz:g}",
                             expected="I_x, I_y, I_z > 0 and I_xz² < I_x·I_z (positive definite)")
    return np.array([[ix, 0.0, -ixz], [0.0, iy, 0.0], [-ixz, 0.0, iz]])


@dataclass
class AxisRun:
    """One axis of a three-axis run."""

    e1: np.ndarray            # attitude error [rad]
    e2: np.ndarray            # rate [rad/s]
    torque: np.ndarray        # jet torque applied (after the delay)
    impulse: float            # ∫|L| dt
    propellant: float         # ∫|L| dt / (l · Isp)
    pulses: int
    late_pulses: int
    late_signs: int
    arrival_time: float | None

    @property
    def limit_cycle(self) -> bool:
        return self.late_pulses >= 2 and self.late_signs == 2


@dataclass
class AxesRun:
    t: np.ndarray
    axes: dict[str, AxisRun]
    settle_window: float
    notes: list[str] = field(default_factory=list)

    @property
    def propellant(self) -> float:
        return float(sum(a.propellant for a in self.axes.values()))


def simulate_axes(designs: dict[str, PhasePlaneDesign], inertia: np.ndarray, e1_0: dict[str, float],
                  e2_0: dict[str, float] | None = None, *, arms: dict[str, float] | None = None,
                  isp: float = 1.0, t_end: float = 60.0, dt: float = 1e-3,
                  settle_window: float | None = None) -> AxesRun:
    """Simulate the three axes under their logics, the common delay and the coupling.

    ``designs`` must share one delay, compensation flag and controller period; their
    levels are ``L_i / I_ii``.  Steps as :func:`~hybridsim.synth.phase_plane.simulate`
    (exact for piecewise-constant torques)."""
    if set(designs) != set(AXES):
        raise SynthesisError(f"axes {sorted(designs)}", expected="x, y and z")
    ds = [designs[a] for a in AXES]
    if len({(d.delay, d.compensate, d.sample) for d in ds}) != 1:
        raise SynthesisError("the axes differ in delay, compensation or sample period",
                             expected="one valve delay and one controller for all three axes")
    if not (t_end > 0 and 0 < dt < t_end):
        raise SynthesisError(f"run t_end={t_end}, dt={dt}", expected="0 < dt < t_end")
    e2_0 = e2_0 or {}
    arms = arms or {a: 1.0 for a in AXES}
    inv = np.linalg.inv(inertia)
    principal = np.diag(inertia)
    d0 = ds[0]
    n = int(round(t_end / dt))
    d_steps = int(round(d0.delay / dt))
    sample_steps = max(1, int(round(d0.sample / dt))) if d0.sample > 0 else 1
    notes = [f"delay rounded to {d_steps * dt:g} s ({d_steps} steps)"] if d0.delay and d_steps * dt != d0.delay else []
    relays = [_Relay(d) for d in ds]

    def logic(p1: np.ndarray, p2: np.ndarray) -> np.ndarray:
        # each axis's logic commands its level a_i = L_i/I_ii: the torque is a_i·I_ii
        return np.array([relays[i].command(float(p1[i]), float(p2[i])) * principal[i] for i in range(3)])
    control = JetController(logic, np.zeros(3), delay_steps=d_steps, sample_steps=sample_steps,
                            compensate=d0.compensate, dt=dt, acceleration=lambda q: q @ inv.T)
    e1 = np.array([float(e1_0.get(a, 0.0)) for a in AXES])
    e2 = np.array([float(e2_0.get(a, 0.0)) for a in AXES])
    E1, E2, TQ = np.empty((n + 1, 3)), np.empty((n + 1, 3)), np.zeros((n + 1, 3))
    for k in range(n + 1):
        E1[k], E2[k] = e1, e2
        if not (np.abs(e1).max() < LARGEST_STATE and np.abs(e2).max() < LARGEST_STATE):
            raise runaway_run(k, dt)
        if k == n:
            break
        u = control.step(k, e1, e2)
        TQ[k] = u
        acc = inv @ u
        e1 = e1 + e2 * dt + 0.5 * acc * dt * dt
        e2 = e2 + acc * dt
    TQ[n] = TQ[n - 1]
    t = np.arange(n + 1) * dt
    window = t_end / 3.0 if settle_window is None else float(settle_window)
    axes = {}
    for i, a in enumerate(AXES):
        U = TQ[:, i]
        impulse, pulses, late_pulses, late_signs = firings(U, t, dt, t_end - window)
        lev = ds[i].levels[-1]
        tol1, tol2 = 2 * lev * dt * dt + 1e-12, 2 * lev * dt + 1e-12
        inside = np.flatnonzero((np.abs(E1[:, i]) <= max(tol1, ds[i].dead_band))
                                & (np.abs(E2[:, i]) <= max(tol2, ds[i].rate_dead_band + tol2)))
        axes[a] = AxisRun(E1[:, i], E2[:, i], U, impulse, impulse / (arms[a] * isp), pulses,
                          late_pulses, late_signs, float(t[inside[0]]) if inside.size else None)
    return AxesRun(t, axes, window, notes)


def axes_run_document(r: AxesRun) -> dict:
    """One three-axis run's numbers per axis (named roll, pitch, yaw), as the JSON gives them."""
    return {"propellant_total": r.propellant, "notes": r.notes,
            "axes": {AXIS_NAMES[a]: {"pulses": ax.pulses, "impulse_torque_s": ax.impulse,
                                     "propellant": ax.propellant, "late_pulses": ax.late_pulses,
                                     "limit_cycle": ax.limit_cycle,
                                     "arrival_in_dead_band_s": ax.arrival_time,
                                     "final_error_rad": float(ax.e1[-1]),
                                     "final_rate_rad_s": float(ax.e2[-1])}
                     for a, ax in r.axes.items()}}
