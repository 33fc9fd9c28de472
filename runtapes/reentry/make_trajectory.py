"""Writes trajectory.csv: the stand-in reference trajectory of the reentry study.

NOT the GDC/B-9U trajectory of seed 000 (which is not in the report's text): a
planar point-mass glide of a delta-wing reusable booster from separation, with
an exponential atmosphere, a speed-of-sound profile and a chosen angle-of-attack
schedule, integrated once and tabulated every 5 s.  Every number below is
"chosen, plausible for a vehicle of this class" unless a seed section is named.

    python runtapes/reentry/make_trajectory.py      # rewrites trajectory.csv
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

MASS = 45_000.0          # kg, as in vehicle.yaml
AREA = 400.0             # m^2 reference (wing) area, as in vehicle.yaml
R_EARTH = 6.371e6        # m
G0 = 9.80665             # m/s^2
RHO0, H_SCALE = 1.225, 7200.0          # exponential atmosphere (kg/m^3, m)
T_END = 395.0            # s: separation to 395 s (seed §6.2, Figs. 6.2-4 to 6.2-8)
H0, V0, GAMMA0 = 62_000.0, 2_600.0, -1.0   # separation: altitude m, speed m/s, flight path deg


def alpha0(t: float) -> float:
    """Angle-of-attack schedule [deg]: 40 deg hypersonic, pulled down to 12 deg by 395 s."""
    return float(np.interp(t, [0, 150, 260, 330, 395], [40.0, 40.0, 24.0, 14.0, 12.0]))


def speed_of_sound(h: float) -> float:
    """A smooth fit of the standard atmosphere's speed of sound [m/s] over 0-80 km."""
    return float(np.interp(h, [0, 11e3, 20e3, 32e3, 47e3, 51e3, 71e3, 80e3],
                           [340.3, 295.1, 295.1, 301.7, 329.8, 329.8, 293.4, 282.5]))


def coefficients(alpha_deg: float) -> tuple[float, float]:
    """Newtonian-like lift and drag of a flat delta wing at ``alpha``: C_L, C_D."""
    a = math.radians(alpha_deg)
    cl = 1.9 * math.sin(a) ** 2 * math.cos(a) + 0.05
    cd = 0.05 + 1.9 * math.sin(a) ** 3
    return cl, cd


def rhs(t, y):
    h, v, gam = y
    rho = RHO0 * math.exp(-h / H_SCALE)
    q = 0.5 * rho * v * v
    cl, cd = coefficients(alpha0(t))
    g = G0 * (R_EARTH / (R_EARTH + h)) ** 2
    return [v * math.sin(gam),
            -q * AREA * cd / MASS - g * math.sin(gam),
            q * AREA * cl / (MASS * v) - (g / v - v / (R_EARTH + h)) * math.cos(gam)]


def main() -> None:
    t = np.arange(0.0, T_END + 1e-9, 5.0)
    sol = solve_ivp(rhs, (0.0, T_END), [H0, V0, math.radians(GAMMA0)], t_eval=t, rtol=1e-10,
                    atol=1e-8, method="DOP853")
    h, v, gam = sol.y
    rho = RHO0 * np.exp(-h / H_SCALE)
    qbar = 0.5 * rho * v * v
    mach = v / np.array([speed_of_sound(x) for x in h])
    lines = ["# Stand-in reference trajectory (NOT the GDC/B-9U data of seed 000): chosen, plausible for",
             "# a delta-wing reusable booster of this class; written by make_trajectory.py (planar point-mass",
             "# glide, exponential atmosphere rho0=1.225 kg/m3, H=7200 m; m=45 t, S=400 m2; alpha schedule",
             "# 40 deg -> 12 deg).  Span 0-395 s after separation as in seed 6.2.",
             "# columns: t [s], h [m], V [m/s], qbar [Pa], mach [-], alpha0 [deg], gamma0 [deg]",
             "t,h,V,qbar,mach,alpha0,gamma0"]
    for row in zip(t, h, v, qbar, mach, [alpha0(x) for x in t], np.degrees(gam)):
        lines.append(",".join(f"{x:.6g}" for x in row))
    Path(__file__).with_name("trajectory.csv").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
