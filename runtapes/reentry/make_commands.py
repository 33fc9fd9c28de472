"""Writes commands.csv: the run schedule of the reentry study as functions of time (seed 000 §6.2).

One row per second (the data update interval), so that the DAC stairsteps reproduce every
edge exactly.  Columns:

* ``alpha_c``, ``phi_c`` [deg]: alternating pitch and bank command pulses, 1 deg high and
  10 s wide, one every 20 s in each axis, signs alternating (pitch on [20k+5, 20k+15),
  bank on [20k+15, 20k+25)) - seed §6.2 ("alternating pulses at 20 sec intervals ... pulse
  height of 1 deg and pulse width of 10 sec");
* ``alpha_c_tri``, ``phi_c_tri`` [deg]: the rate-command test of Fig. 6.2-8: alternating
  rate pulses of 0.04 deg/s, 50 s wide, i.e. a triangular wave of attitude (2 deg peak);
* ``lat_on``: 1 once rudder and aileron are on (220 s), ``aps_on``: 1 until the APS is
  turned off (240 s); the elevons are on throughout (seed §6.2 blending strategy);
* ``alpha_c_sat``, ``phi_c_sat``, ``r_c_sat``, ``psi_c_sat``: the saturating commands of
  reentry_saturating.yaml, sized so that each surface command passes its limit (the blending
  logic of Eq. 4.2-24 then has something to do): alpha_c 20 deg on [20, 30) s and -20 deg on
  [225, 235) s (|K_alpha| = 1.4 deg/deg: an elevon command of 28 deg against the 20 deg
  limit); a 30 deg bank command on [221, 231) s (K_phi_a = 0.85 at 221 s: 26 deg of aileron
  command against 15 deg); a yaw-rate command of 3 deg/s on [232, 236) s (K_r_r = -10.5 at
  232 s: 32 deg of rudder command against 15 deg), with the heading command its integral
  (12 deg).  The lateral commands fall between the surfaces coming on (220 s) and the APS
  going off (240 s): the region where both systems are effective (seed §4.2).

    python runtapes/reentry/make_commands.py
"""
from pathlib import Path

import numpy as np

LENGTH = 395


def pulses(t: np.ndarray, start: float) -> np.ndarray:
    k = np.floor((t - start) / 20.0)
    on = (t >= start) & ((t - start) - 20.0 * k < 10.0)
    return np.where(on, np.where(k % 2 == 0, 1.0, -1.0), 0.0)


def triangle(t: np.ndarray, start: float) -> np.ndarray:
    rate = np.where(t < start, 0.0, np.where(np.floor((t - start) / 50.0) % 2 == 0, 0.04, -0.04))
    return np.concatenate([[0.0], np.cumsum(rate[:-1])])     # 1 s steps: exact integral of the pulses


def window(t: np.ndarray, start: float, end: float, height: float) -> np.ndarray:
    return np.where((t >= start) & (t < end), height, 0.0)


def main() -> None:
    t = np.arange(LENGTH + 1, dtype=float)
    cols = {"alpha_c": pulses(t, 5.0), "phi_c": pulses(t, 15.0),
            "alpha_c_tri": triangle(t, 5.0), "phi_c_tri": triangle(t, 30.0),
            "lat_on": (t >= 220).astype(float), "aps_on": (t < 240).astype(float),
            "alpha_c_sat": window(t, 20, 30, 20.0) + window(t, 225, 235, -20.0),
            "phi_c_sat": window(t, 221, 231, 30.0), "r_c_sat": window(t, 232, 236, 3.0)}
    cols["psi_c_sat"] = np.concatenate([[0.0], np.cumsum(cols["r_c_sat"][:-1])])   # 1 s steps: exact
    lines = ["t," + ",".join(cols)]
    for i, ti in enumerate(t):
        lines.append(f"{ti:g}," + ",".join(f"{cols[c][i]:.6g}" for c in cols))
    Path(__file__).with_name("commands.csv").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
