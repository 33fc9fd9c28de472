"""Writes hinge_moments.csv: the elevon and rudder hinge moment per degree of deflection along
the stand-in trajectory, for the hydraulic-weight term of the reentry study's index (seed 000
§4.4.3-4.4.4).

The seed has no hinge-moment coefficients either ("since the hinge moment coefficient data are
not available at present, a method to approximate the hinge moment coefficients by using
available aerodynamic force coefficient data ... is given in Appendix C"); its method, in the
form used here: the surface's share of the force, q S C_N,delta delta, acts at the surface's
centre of pressure a distance x_h behind the hinge line, so

    H_m = qbar * S * C_L_de(M) * (pi/180) * x_h * delta      (N m, delta in deg)

with C_L_de (elevon) and C_Y_dr (rudder) the control force derivatives of vehicle.yaml at the
Mach number of the trajectory (coefficients.csv, straight lines between the table's Mach
points, held beyond them) and x_h = 0.4 x the surface chord (chosen: a flap's centre of
pressure at 40 % of its chord; elevon chord 3.0 m, rudder chord 2.5 m, chosen, plausible for a
vehicle of this class).  STAND-IN numbers, not the GDC/B-9U's.

    python runtapes/reentry/make_hinge_moments.py
"""
from pathlib import Path

import numpy as np
import yaml

HERE = Path(__file__).resolve().parent
X_H = {"elevon": 0.4 * 3.0, "rudder": 0.4 * 2.5}     # m, chosen (see above)


def main() -> None:
    veh = yaml.safe_load((HERE / "vehicle.yaml").read_text())
    aero, S = veh["aero"], float(veh["mass"]["S"]["value"])
    lines = [ln for ln in (HERE / "coefficients.csv").read_text().splitlines() if not ln.startswith("#")]
    head = lines[0].split(",")
    rows = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:] if ln.strip()])
    col = {h: rows[:, i] for i, h in enumerate(head)}
    t, qbar, mach = col["t"], col["qbar"], col["mach"]
    per_deg = np.pi / 180.0
    he = qbar * S * np.interp(mach, aero["mach"], aero["C_L_de"]) * per_deg * X_H["elevon"]
    hr = qbar * S * np.abs(np.interp(mach, aero["mach"], aero["C_Y_dr"])) * per_deg * X_H["rudder"]
    out = ["# hinge moment per degree of deflection [N m/deg] along the stand-in trajectory: "
           "qbar S C_(L_de|Y_dr)(M) (pi/180) x_h, x_h = 1.2 m (elevon), 1.0 m (rudder): chosen "
           "(make_hinge_moments.py; STAND-IN data, seed 000 App. C method)",
           "t,Hm_e_per_deg,Hm_r_per_deg"]
    out += [f"{a:g},{b:.6g},{c:.6g}" for a, b, c in zip(t, he, hr)]
    (HERE / "hinge_moments.csv").write_text("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
