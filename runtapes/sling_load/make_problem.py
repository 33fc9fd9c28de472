"""Write ``sling_load.yaml``, the nonlinear helicopter / sling / container problem.

One table of data (value, unit, source) and one list of named pieces (thrust,
sling tension, load air velocity ...) become the problem's ``constants:`` (each
with its source as a comment) and ``define:`` sections; the file is generated so
that the data table and its sources stay in one place.

    python runtapes/sling_load/make_problem.py      # rewrites sling_load.yaml next to it
"""
from __future__ import annotations

from pathlib import Path

HERE = Path(__file__).resolve().parent

# ------------------------------------------------------------------ data: (value, unit, source)
CONSTANTS: list[tuple[str, str, str, str]] = [
    ("g", "9.81", "m/s2", "standard gravity (seed Eq. 12 with 9.81 gives 1.3236 rad/s)"),
    ("rho", "1.225", "kg/m3", "ISA sea level"),
    ("m_H", "16000.0", "kg", "seed Sec. 2: 16 t helicopter gross weight"),
    ("m_L", "4000.0", "kg", "seed Sec. 5 reference case: 4 t container"),
    ("l_S", "7.0", "m", "seed Sec. 5: 7 m sling; here hook to load CG under the static load"),
    ("V_kt", "0.0", "kt", "flight speed of the trim (seed: hover to 140 kt)"),
    ("V", "V_kt*0.514444", "m/s", "V_kt in m/s"),
    ("EA_S", "5.0e6", "N", "chosen, plausible sling stiffness EA (vertical mode IX near 15 rad/s)"),
    ("c_S", "EA_S/l_S", "N/m", "seed Sec. 3: the sling spring constant is a function of its length"),
    ("m_red", "m_L*m_H/(m_L + m_H)", "kg", "reduced mass of the vertical sling mode"),
    ("zeta_S", "0.05", "-", "chosen: sling damping ratio of the vertical mode"),
    ("d_S", "2*zeta_S*sqrt(c_S*m_red)", "N s/m", "sling damping constant from zeta_S"),
    ("l_0", "l_S - m_L*g/c_S", "m", "unstretched length: the static load stretches it to l_S"),
    ("h_C", "2.4", "m", "seed Sec. 2: container edge 2.4 m"),
    ("w_C", "2.4", "m", "seed Sec. 2"),
    ("l_C", "2.4", "m", "seed Sec. 2"),
    ("C_D", "1.05", "-", "cube drag coefficient, face on (Hoerner, Fluid-Dynamic Drag, 1965)"),
    ("q_A", "rho/2*h_C*w_C", "kg/m", "seed Eq. 66 without V^2: q_C = rho/2 h_C w_C"),
    ("I_Lz", "m_L*(l_C**2 + w_C**2)/12", "kg m2", "seed Eq. 76"),
    ("d_sw", "0.1*I_Lz", "N m s", "chosen: swivel friction, 0.1 1/s yaw damping of the load"),
    ("aero_H", "1.0", "-", "1: helicopter aerodynamic derivatives on; 0: zero-aerodynamics limit"),
    ("aero_L", "1.0", "-", "1: container aerodynamics on; 0: off (seed Figs. 4-5 use no load aero)"),
    ("T_dc", "3300.0", "N/%", "chosen: rotor thrust per % collective (20 t hover near 60 %)"),
    ("f_e", "5.0", "m2", "chosen, plausible equivalent flat-plate drag area of a 16 t helicopter"),
    ("f_y", "15.0", "m2", "chosen, plausible side flat-plate area"),
    ("X_u", "-0.02", "1/s", "chosen: rotor speed damping (order of Padfield's hover values)"),
    ("Y_v", "-0.05", "1/s", "chosen: rotor side-force damping"),
    ("L_v", "-0.03", "rad/(s m)", "chosen: dihedral effect"),
    ("N_v", "0.005", "rad/(s m)", "chosen: weathercock stability"),
    ("N_r", "-0.3", "1/s", "chosen: yaw damping"),
    ("M_db", "0.06", "rad/s2/cm", "chosen: pitch control power per cm of longitudinal cyclic"),
    ("L_da", "0.15", "rad/s2/cm", "chosen: roll control power per cm of lateral cyclic"),
    ("N_dp", "0.05", "rad/s2/cm", "chosen: yaw control power per cm of pedal"),
    ("N_dc", "0.004", "rad/s2/%", "chosen: main-rotor torque reaction per % collective"),
    ("K_th", "66.7", "cm/rad", "AFCS pitch attitude gain (chosen: 2 rad/s, zeta 0.7 at hover)"),
    ("K_q", "38.3", "cm s/rad", "AFCS pitch rate gain"),
    ("K_ph", "60.0", "cm/rad", "AFCS roll attitude gain (chosen: 3 rad/s, zeta 0.7 at hover)"),
    ("K_p", "14.7", "cm s/rad", "AFCS roll rate gain"),
    ("K_ps", "20.0", "cm/rad", "AFCS heading hold (chosen: 1 rad/s)"),
    ("K_r", "22.0", "cm s/rad", "AFCS yaw rate gain"),
    ("tau_s", "0.1", "s", "chosen: series actuator time constant"),
    ("auth_b", "3.0", "cm", "seed Eq. 52: AFCS authority +-10 % cyclic = 3 cm longitudinal"),
    ("auth_a", "2.0", "cm", "seed Eq. 52: 2 cm lateral"),
    ("rate_b", "5.0", "cm/s", "chosen: series actuator rate limit"),
    ("rate_a", "5.0", "cm/s", "chosen: series actuator rate limit"),
    ("dc_trim", "(m_H + m_L)*g/T_dc", "%", "pilot collective (the hover trim; trim sets it)"),
    ("db_trim", "0.0", "cm", "pilot longitudinal cyclic (trim result)"),
    ("da_trim", "0.0", "cm", "pilot lateral cyclic (trim result)"),
    ("dp_trim", "-4.75", "cm", "pilot pedal (near the hover trim -4.7564; trim sets it exactly)"),
    ("th_ref", "0.0", "rad", "AFCS pitch attitude reference (trim result)"),
    ("ph_ref", "0.0", "rad", "AFCS roll attitude reference (trim result)"),
    ("ps_ref", "0.0", "rad", "AFCS heading reference"),
    ("X_trgt", "0.0", "m", "positioning target north (seed Sec. 5: 20 m)"),
    ("Y_trgt", "0.0", "m", "positioning target east"),
] + [(f"K_{c}{i}", "0.0", "cm per output unit", f"position controller K_y, input {c}, output {i} "
      "(seed Eq. 23 order)") for c in ("b", "a") for i in range(1, 9)]

STATES: list[tuple[str, str, float, float, str]] = [
    ("x_H", "m", 0.0, 40.0, "helicopter north position"),
    ("y_H", "m", 0.0, 40.0, "helicopter east position"),
    ("u_H", "m/s", 0.0, 80.0, "helicopter north speed (heading-level axes)"),
    ("v_H", "m/s", 0.0, 10.0, "helicopter east speed"),
    ("w_H", "m/s", 0.0, 5.0, "helicopter vertical speed (down)"),
    ("th_H", "rad", 0.0, 0.3, "helicopter pitch attitude"),
    ("q_H", "rad/s", 0.0, 0.5, "helicopter pitch rate"),
    ("ph_H", "rad", 0.0, 0.3, "helicopter roll attitude"),
    ("p_H", "rad/s", 0.0, 0.5, "helicopter roll rate"),
    ("ps_H", "rad", 0.0, 0.2, "helicopter heading"),
    ("r_H", "rad/s", 0.0, 0.2, "helicopter yaw rate"),
    ("dx", "m", 0.0, 5.0, "load CG relative to the hook, north"),
    ("dy", "m", 0.0, 5.0, "load CG relative to the hook, east"),
    ("dz", "m", 7.0, 35.0, "load CG relative to the hook, down"),
    ("du", "m/s", 0.0, 5.0, "load speed relative to the hook, north"),
    ("dv", "m/s", 0.0, 5.0, "load speed relative to the hook, east"),
    ("dw", "m/s", 0.0, 2.0, "load speed relative to the hook, down"),
    ("ps_L", "rad", 0.0, 3.2, "load yaw about the swivel"),
    ("r_L", "rad/s", 0.0, 2.0, "load yaw rate"),
    ("db_s", "cm", 0.0, 3.0, "AFCS series actuator, longitudinal cyclic"),
    ("da_s", "cm", 0.0, 2.0, "AFCS series actuator, lateral cyclic"),
]

INPUTS = {
    "dc_u": ("0", "%", "collective input on top of the trim (linearisation input dc)"),
    "db_u": ("0", "cm", "longitudinal cyclic input into the AFCS series path (input db)"),
    "da_u": ("0", "cm", "lateral cyclic input into the AFCS series path (input da)"),
    "dp_u": ("0", "cm", "pedal input (input dp)"),
    "u_g": ("0", "m/s", "turbulence north (seed Eq. 14)"),
    "v_g": ("0", "m/s", "turbulence east"),
    "w_g": ("0", "m/s", "turbulence down"),
    "db_t": ("0", "cm", "control turbulence, longitudinal cyclic (seed Eq. 13)"),
    "da_t": ("0", "cm", "control turbulence, lateral cyclic (seed Eq. 13)"),
}

FUNCTIONS = {   # derivatives scheduled with airspeed (m/s): 0, 20, 40, 60, 72 (140 kt)
    "Mq": ([0, 20, 40, 60, 72], [-0.5, -0.6, -0.8, -1.0, -1.1], "1/s, chosen: pitch damping"),
    "Mu": ([0, 20, 40, 60, 72], [0.010, 0.006, 0.004, 0.004, 0.005],
           "rad/(s m), chosen: speed stability (cyclic trim grows with speed)"),
    "Lp": ([0, 20, 40, 60, 72], [-2.0, -2.2, -2.4, -2.6, -2.7], "1/s, chosen: roll damping"),
    "Zw": ([0, 20, 40, 60, 72], [-0.30, -0.45, -0.60, -0.70, -0.75], "1/s, chosen: heave damping"),
}


def _cn_table() -> tuple[list[float], list[float]]:
    """Container yaw-moment polar C_N(beta), beta in degrees (seed appendix, text after Eq. 72).

    Zero at 0 and 90 deg (a face into the wind) and at 15 deg; restoring (N > 0 for
    beta > 0: beta = -psi_L in a head wind, so N turns the container back)
    between 0 and 15 deg, destabilising beyond (the container turns on to the
    next face).  The shape follows the seed's description; the values are
    chosen (the seed's wind-tunnel polars [4] are not in the OCR).
    """
    base_x = [0.0, 7.5, 15.0, 40.0, 75.0]
    base_y = [0.0, 0.03, 0.0, -0.05, -0.03]
    xs, ys = [], []
    for k in (-1, 0):
        for x, y in zip(base_x, base_y):
            xs.append(90.0 * k + x)
            ys.append(y)
    xs.append(90.0)
    ys.append(0.0)
    return xs, ys


# ------------------------------------------------------------------ the named pieces
PIECES: list[tuple[str, str, str]] = [
    ("ua", "u_H - u_g", "helicopter air velocity north"),
    ("va", "v_H - v_g", "helicopter air velocity east"),
    ("wa", "w_H - w_g", "helicopter air velocity down"),
    ("Va", "sqrt(ua**2 + va**2 + wa**2)", "helicopter airspeed"),
    ("T", "T_dc*(dc_trim + dc_u)", "rotor thrust (along the fuselage vertical)"),
    ("X_H", "-T*sin(th_H) + aero_H*(m_H*X_u*ua - 0.5*rho*f_e*Va*ua)", "helicopter force north (no sling)"),
    ("Y_H", "T*sin(ph_H)*cos(th_H) + aero_H*(m_H*Y_v*va - 0.5*rho*f_y*Va*va)", "force east"),
    ("Z_H", "-T*cos(th_H)*cos(ph_H) + aero_H*m_H*table(Zw, Va)*wa + m_H*g", "force down, with weight"),
    ("Ls", "sqrt(dx**2 + dy**2 + dz**2)", "sling length (hook to load CG)"),
    ("Lrate", "(dx*du + dy*dv + dz*dw)/Ls", "sling stretch rate"),
    ("F_S", "max(0, c_S*(Ls - l_0) + d_S*Lrate)", "sling tension (a spring-damper that cannot push)"),
    ("uL", "u_H + du - u_g", "load air velocity north"),
    ("vL", "v_H + dv - v_g", "load air velocity east"),
    ("wL", "w_H + dw - w_g", "load air velocity down"),
    ("VL", "sqrt(uL**2 + vL**2 + wL**2)", "load airspeed"),
    ("ub", "cos(ps_L)*uL + sin(ps_L)*vL", "load air velocity, container x axis"),
    ("vb", "-sin(ps_L)*uL + cos(ps_L)*vL", "load air velocity, container y axis"),
    ("beta_L", "57.29578*atan(vb/sqrt(ub**2 + 0.25))",
     "container sideslip, deg (seed Eq. 72; regularised below 0.5 m/s so it exists in hover)"),
    ("N_L", "aero_L*q_A*l_C*table(CN, beta_L)*(ub**2 + vb**2)", "container yaw moment (seed Eq. 73)"),
    ("FLx", "-aero_L*q_A*C_D*VL*uL", "container drag north (seed Eq. 65, C_X = C_Y = C_Z)"),
    ("FLy", "-aero_L*q_A*C_D*VL*vL", "container drag east"),
    ("FLz", "-aero_L*q_A*C_D*VL*wL", "container drag down"),
    ("aH_x", "(X_H + F_S*dx/Ls)/m_H", "helicopter acceleration north"),
    ("aH_y", "(Y_H + F_S*dy/Ls)/m_H", "helicopter acceleration east"),
    ("aH_z", "(Z_H + F_S*dz/Ls)/m_H", "helicopter acceleration down"),
    ("th_P", "57.29578*atan(dx/dz)", "longitudinal pendulum angle, deg (load ahead > 0)"),
    ("ph_P", "57.29578*atan(-dy/dz)", "lateral pendulum angle, deg (load to the left > 0)"),
    ("th_Pd", "57.29578*(du*dz - dx*dw)/(dx**2 + dz**2)", "its rate, deg/s"),
    ("ph_Pd", "57.29578*(dy*dw - dv*dz)/(dy**2 + dz**2)", "its rate, deg/s"),
    ("db_pos", "-(K_b1*(x_H - X_trgt) + K_b2*u_H + K_b3*(y_H - Y_trgt) + K_b4*v_H + K_b5*ph_P "
               "+ K_b6*ph_Pd + K_b7*th_P + K_b8*th_Pd)", "position controller, long. cyclic (Eq. 23)"),
    ("da_pos", "-(K_a1*(x_H - X_trgt) + K_a2*u_H + K_a3*(y_H - Y_trgt) + K_a4*v_H + K_a5*ph_P "
               "+ K_a6*ph_Pd + K_a7*th_P + K_a8*th_Pd)", "position controller, lateral cyclic"),
    ("db_cmd", "-(K_th*(th_H - th_ref) + K_q*q_H) + db_u + db_t + db_pos",
     "AFCS pitch attitude hold + inputs into the series actuator"),
    ("da_cmd", "-(K_ph*(ph_H - ph_ref) + K_p*p_H) + da_u + da_t + da_pos", "AFCS roll attitude hold"),
    ("dp_afcs", "-(K_ps*(ps_H - ps_ref) + K_r*r_H)", "AFCS heading hold"),
]

EQUATIONS = {
    "x_H": "u_H",
    "y_H": "v_H",
    "u_H": "aH_x",
    "v_H": "aH_y",
    "w_H": "aH_z",
    "th_H": "q_H",
    "q_H": "aero_H*(table(Mu, Va)*ua + table(Mq, Va)*q_H) + M_db*(db_trim + db_s)",
    "ph_H": "p_H",
    "p_H": "aero_H*(L_v*va + table(Lp, Va)*p_H) + L_da*(da_trim + da_s)",
    "ps_H": "r_H",
    "r_H": "aero_H*(N_v*va + N_r*r_H) + N_dp*(dp_trim + dp_u + dp_afcs) + N_dc*(dc_trim + dc_u)",
    "dx": "du",
    "dy": "dv",
    "dz": "dw",
    "du": "(FLx - F_S*dx/Ls)/m_L - aH_x",
    "dv": "(FLy - F_S*dy/Ls)/m_L - aH_y",
    "dw": "(FLz - F_S*dz/Ls)/m_L + g - aH_z",
    "ps_L": "r_L",
    "r_L": "(N_L - d_sw*r_L)/I_Lz",
    "db_s": "limit((limit(db_cmd, -auth_b, auth_b) - db_s)/tau_s, -rate_b, rate_b)",
    "da_s": "limit((limit(da_cmd, -auth_a, auth_a) - da_s)/tau_s, -rate_a, rate_a)",
}


def render() -> str:
    lines = [
        "# Helicopter sling-load positioning (seed 001): the nonlinear problem in engineering units.",
        "# GENERATED by make_problem.py from its data table; edit that and rerun it, not this file.",
        "#",
        "# STAND-IN DATA.  The seed's CH-53 derivatives and the container's wind-tunnel polars are",
        "# not in the OCR.  This is a documented stand-in heavy helicopter (16 t, hover to 140 kt,",
        "# quasi-nonlinear: linear derivatives scheduled with airspeed) carrying a 2.4 m cube on",
        "# one elastic sling; it is NOT the seed's CH-53 data.  Every number says where it came",
        "# from (a seed section/equation, a textbook figure, or 'chosen': plausible for this class).",
        "#",
        "# Degrees of freedom (what the positioning task needs): helicopter north/east position",
        "# and speed, vertical speed, pitch, roll and yaw (small-angle kinematics, heading-level",
        "# axes); the load CG relative to the hook (3 translations: the two pendulum angles and",
        "# the sling stretch, seed mode IX); the load's yaw about the swivel joint (the seed's",
        "# rod, Eqs. 60-62, reduced to the swivel: the rod's own pitch/roll DOFs (modes X, XI)",
        "# are not modelled, the hook is at the helicopter CG).  AFCS: attitude hold into series",
        "# actuators with authority (+-3 cm / +-2 cm, seed Eq. 52) and rate limits.",
        "#",
    ]
    doc = ["problem: 1", "name: helicopter sling load (stand-in data)",
           "patch: auto                         # the analog patch is generated from the equations",
           "patchboard: ../../patchboards/auto/sling_load.yaml",
           "machine: {multipliers: 64}          # chosen: the study needs 51 (two consoles pooled)",
           "description: >-",
           "  Stand-in heavy helicopter with a 2.4 m container on an elastic sling, AFCS attitude",
           "  hold with series-actuator authority and rate limits, LQ output-feedback position",
           "  controller gains K_b*, K_a* (zero: controller off).", "states:"]
    for name, unit, ic, mx, note in STATES:
        doc.append(f"  {name}: {{unit: {unit}, ic: {ic}, max: {mx}}}    # {note}")
    doc.append("constants:")
    for name, value, unit, source in CONSTANTS:
        doc.append(f"  {name}: {value}    # [{unit}] {source}")
    doc.append("inputs:")
    for name, (value, unit, note) in INPUTS.items():
        doc.append(f"  {name}: \"{value}\"    # [{unit}] {note}")
    doc.append("functions:")
    for name, (x, y, note) in FUNCTIONS.items():
        doc.append(f"  {name}: {{x: {x}, y: {y}}}    # {note}; x = airspeed m/s")
    cx, cy = _cn_table()
    doc.append(f"  CN: {{x: {cx}, y: {cy}}}    # container yaw-moment polar, x = sideslip deg "
               "(shape: seed appendix; values chosen)")
    doc.append("define:                             # intermediate variables, in order")
    for name, text, note in PIECES:
        doc.append(f"  {name}: \"{text}\"    # {note}")
    doc.append("equations:")
    for name, text in EQUATIONS.items():
        doc.append(f"  {name}: \"{text}\"")
    doc += ["time_scale: 10",
            "run: {length: 60.0, step: 0.005, interrupt: 0.1, method: rk4, record_every: 10}",
            "dynamic_check: {length: 10, tolerance: 0.5}",
            "output: ../../out/sling_load",
            "tape: ../../out/sling_load/sling_load_tape.yaml"]
    return "\n".join(lines + doc) + "\n"


def main() -> None:
    (HERE / "sling_load.yaml").write_text(render())


if __name__ == "__main__":
    main()
