"""Stand-in data for the ascent load-relief study (seed 000 §3, §6.1).

The seed's vehicle data (MDAC configuration 20, the MSFC zero-lift trajectory) are
not in the OCR.  This script builds a *documented stand-in*: a mated booster/orbiter
of the Phase B class flown along a zero-lift gravity turn integrated here, with
aerodynamic and mass data chosen plausible for a vehicle of this class.  It is
never the original.  Every number below says where it came from: a number the
seed gives (section/equation) or "chosen".

Writes (each with its provenance as '#' comment lines at the top):

* ``trajectory.csv`` — per flight second 0…110 s: mass, pitch inertia, thrust,
  c.g. and c.p. stations, dynamic pressure, Mach, velocity, flight-path angle,
  aerodynamic and elevon derivatives, orbiter data for the interface loads;
* ``winds.csv`` — the two synthetic headwind profiles as wind angles of attack
  aw_A(t), aw_B(t) (seed §6.1: "two synthetic wind profiles"), each with a gust
  near maximum dynamic pressure.

Run: ``python runtapes/ascent/make_data.py`` (deterministic; no random numbers).
The trim histories (``trim.csv``) are then solved by ``hybridsim synth trim-history
runtapes/ascent/trim.yaml``.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

HERE = Path(__file__).resolve().parent

# ---------------------------------------------------------------- vehicle (chosen)
M0 = 2.0e6          # kg, mated lift-off mass — chosen, Phase B fully reusable class
MDOT = 9.5e3        # kg/s, booster propellant flow — chosen (= T_vac/(Isp·g0), Isp ≈ 350 s)
T_SL = 2.90e7       # N, sea-level thrust — chosen (lift-off T/W ≈ 1.48)
T_VAC = 3.25e7      # N, vacuum thrust — chosen
S_REF = 600.0       # m², reference area — chosen
CA = 0.22           # axial-force coefficient (transonic bump added below) — chosen
I0 = 1.6e9          # kg m², pitch inertia at lift-off — chosen; falls as mass^1.2
RHO0, HS = 1.225, 7200.0    # exponential atmosphere — textbook
P0 = 101325.0
G0 = 9.80665
T_KICK, KICK = 8.0, math.radians(0.9)   # pitch-over kick — chosen so that max q is near 65 s

# orbiter and interface geometry (seed Fig. 3.3-1 names the points; values chosen)
M_ORB = 3.2e5       # kg, orbiter mass (constant during booster burn) — chosen
I_ORB = 1.8e8       # kg m², orbiter pitch inertia — chosen
F_ORB_N = 0.70      # orbiter share of the mated normal-force slope — chosen
X_CPO = -2.0        # m, orbiter c.p. relative to its c.g. (aft: wing) — chosen
CN0_ORB = 0.012     # orbiter normal-force coefficient at zero α (wing incidence, ref S) — chosen
CND_E = 0.60        # elevon normal-force derivative per rad (ref S; + = trailing edge down, lift up) — chosen
X_EO = -14.0        # m, elevon station relative to the orbiter c.g. — chosen
E_T = 1.3           # m, thrust line offset from the mated c.g. (the c.g. lies toward the orbiter) — chosen


def mach_tables(M):
    """Normal-force slope (per rad, ref S) and c.p. ahead of the c.g. shift — chosen shapes."""
    cna = 2.6 + 0.9 * np.exp(-((M - 1.15) / 0.35) ** 2) - 0.15 * np.clip(M - 1.5, 0, 2)
    bump = 0.15 * np.exp(-((M - 1.1) / 0.3) ** 2)
    return cna, CA + bump


def trajectory(t_end: float = 110.0):
    """Zero-lift gravity turn: vertical rise, a small kick at T_KICK, then γ̇ = −g cosγ / V."""
    def atm(h):
        rho = RHO0 * np.exp(-h / HS)
        p = P0 * np.exp(-h / HS)
        a = np.maximum(295.0, 340.3 - 0.0040 * h)
        return rho, p, a

    def rhs(t, y):
        V, gam, h = y
        m = M0 - MDOT * t
        rho, p, a = atm(h)
        T = T_VAC - (T_VAC - T_SL) * p / P0
        q = 0.5 * rho * V * V
        _, ca = mach_tables(V / a)
        D = q * S_REF * ca
        dV = (T - D) / m - G0 * math.sin(gam)
        dgam = 0.0 if t < T_KICK else -G0 * math.cos(gam) / max(V, 1.0)
        return [dV, dgam, V * math.sin(gam)]

    s1 = solve_ivp(rhs, (0.0, T_KICK), [0.1, math.pi / 2, 0.0], rtol=1e-10, atol=1e-8, dense_output=True)
    V, gam, h = s1.y[:, -1]
    s2 = solve_ivp(rhs, (T_KICK, t_end), [V, gam - KICK, h], rtol=1e-10, atol=1e-8, dense_output=True)
    t = np.arange(0.0, t_end + 1e-9, 1.0)
    Y = np.where(t <= T_KICK, s1.sol(np.minimum(t, T_KICK)), s2.sol(np.maximum(t, T_KICK)))
    V, gam, h = Y
    m = M0 - MDOT * t
    rho, p, a = atm(h)
    T = T_VAC - (T_VAC - T_SL) * p / P0
    q = 0.5 * rho * V * V
    M = V / a
    cna, ca = mach_tables(M)
    return dict(t=t, V=V, gamma=gam, h=h, m=m, T=T, qbar=q, mach=M, CNa=cna, CA=ca)


def build() -> tuple[dict, dict]:
    d = trajectory()
    t, m, M = d["t"], d["m"], d["mach"]
    frac = (M0 - m) / (MDOT * 110.0)                  # 0 … 1 over the burn
    d["I"] = I0 * (m / M0) ** 1.2                     # chosen scaling with mass
    d["lc"] = 31.0 + 3.0 * frac                       # m, gimbal to c.g. — chosen (c.g. moves forward)
    d["xcp"] = 5.0 + 4.0 * np.exp(-((M - 1.1) / 0.4) ** 2)   # m, c.p. ahead of c.g. — chosen
    d["lo"] = 4.0 - 2.5 * frac                        # m, orbiter c.g. ahead of mated c.g. — chosen
    d["xe"] = d["lo"] + X_EO                          # m, elevon station relative to the mated c.g.
    d["Tc"] = d["T"]                                  # all engines gimbal (seed Fig. 3.2-1: one TVC channel)
    d["eT"] = np.full_like(t, E_T)
    # winds: headwind speed over altitude, a jet near 11–12 km, and a gust near max q
    tq = float(t[np.argmax(d["qbar"])])
    winds = {}
    for name, (wpk, hpk, width, gust, tg) in {
            "aw_A": (90.0, 11500.0, 5000.0, 15.0, tq),           # chosen
            "aw_B": (70.0, 9500.0, 3500.0, 24.0, tq - 6.0)}.items():   # chosen: lower, sharper
        w = wpk * np.exp(-((d["h"] - hpk) / width) ** 2)
        g = np.where(np.abs(t - tg) < 5.0, 0.5 * gust * (1 + np.cos(np.pi * (t - tg) / 5.0)), 0.0)
        winds[name] = (w + g) * np.sin(d["gamma"]) / np.maximum(d["V"], 30.0)   # rad, α_w = w sinγ / V
    d["tq"] = tq
    return d, winds


HEADER = """# Stand-in data for hybridsim's ascent load-relief study (seed 000 §3, §6.1) — NOT the original
# MDAC-20 / MSFC trajectory data, which are not in the seed's OCR.  Written by make_data.py.
# Every column: where it came from.
#   t      s      flight time
#   V      m/s    velocity       }} zero-lift gravity turn integrated in make_data.py (scipy, rtol 1e-10):
#   gamma  rad    flight path    }} lift-off mass 2.0e6 kg, flow 9.5e3 kg/s, thrust 2.90e7 N (sea level) ..
#   h      m      altitude       }} 3.25e7 N (vacuum), S = 600 m², kick 0.9° at 8 s — all chosen, plausible
#   m      kg     mated mass     }} for a Phase B fully reusable booster/orbiter; exponential atmosphere
#   T      N      thrust         }} (ρ0 = 1.225 kg/m³, H = 7.2 km, textbook)
#   qbar   Pa     dynamic pressure (max near {tq:g} s; the issue asks 60–70 s)
#   mach   -      Mach number (speed of sound 340.3 − 0.004 h m/s, ≥ 295 m/s; textbook)
#   CNa    1/rad  mated normal-force slope, ref S — chosen (2.6, transonic peak 3.5)
#   CA     -      axial-force coefficient — chosen (0.22, transonic bump 0.15)
#   I      kg m²  mated pitch inertia: 1.6e9·(m/m0)^1.2 — chosen
#   lc     m      engine gimbal to c.g.: 31 → 34 m — chosen
#   xcp    m      c.p. ahead of c.g. (unstable): 5 m, 9 m transonic — chosen
#   lo     m      orbiter c.g. ahead of the mated c.g.: 4 → 1.5 m — chosen
#   xe     m      elevon station relative to the mated c.g. (orbiter c.g. − 14 m) — chosen
#   Tc     N      gimballed thrust (all engines gimbal) — chosen = T
#   eT     m      thrust line offset from the mated c.g. (the c.g. lies toward the orbiter) — chosen 1.3 m
# Constants (in the problem file): orbiter mass 3.2e5 kg, orbiter pitch inertia 1.8e8 kg m², orbiter share of
# the normal-force slope 0.70, orbiter c.p. 2 m aft of its c.g., orbiter CN0 = 0.012, elevon CNδ = 0.60/rad
# (ref S) — all chosen, plausible for a vehicle of this class.
"""

WIND_HEADER = """# Stand-in synthetic headwind profiles for hybridsim's ascent study (seed 000 §6.1: two synthetic
# wind profiles aw_A(t), aw_B(t) drive the optimisation) — NOT the seed's profiles, which are not in the OCR.
# Written by make_data.py.  Columns: t [s]; aw_A, aw_B [rad] = wind angle of attack w(h)·sin(gamma)/V along
# the stand-in trajectory, w(h) a headwind jet (A: 90 m/s at 11.5 km, B: 70 m/s at 9.5 km) plus a
# (1 − cos) gust of 10 s (A: 15 m/s at max q, {tq:g} s; B: 24 m/s at {tqb:g} s) — all chosen.
"""


def write(path: Path, header: str, cols: dict[str, np.ndarray]) -> None:
    names = list(cols)
    rows = [",".join(names)]
    for i in range(len(cols[names[0]])):
        rows.append(",".join(f"{cols[n][i]:.10g}" for n in names))
    path.write_text(header + "\n".join(rows) + "\n", encoding="utf-8")


def main() -> None:
    d, winds = build()
    keys = ["t", "V", "gamma", "h", "m", "T", "qbar", "mach", "CNa", "CA", "I", "lc", "xcp", "lo", "xe",
            "Tc", "eT"]
    write(HERE / "trajectory.csv", HEADER.format(tq=d["tq"]), {k: d[k] for k in keys})
    write(HERE / "winds.csv", WIND_HEADER.format(tq=d["tq"], tqb=d["tq"] - 6.0),
          {"t": d["t"], **winds})
    i = int(np.argmax(d["qbar"]))
    print(f"max q {d['qbar'][i]:.0f} Pa at t = {d['t'][i]:g} s, Mach {d['mach'][i]:.2f}, "
          f"h {d['h'][i]:.0f} m; at 100 s: V {d['V'][100]:.0f} m/s, h {d['h'][100]:.0f} m, "
          f"m {d['m'][100]:.3g} kg; peak aw_A {np.degrees(winds['aw_A']).max():.2f}°, "
          f"aw_B {np.degrees(winds['aw_B']).max():.2f}°")


if __name__ == "__main__":
    main()
