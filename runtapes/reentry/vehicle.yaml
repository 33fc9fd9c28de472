# Stand-in vehicle data of the reentry study (seed 000 §4, §6.2).  NOT the GDC/B-9U
# booster data of the seed (they are not in the report's text): a delta-wing reusable
# booster of that class, reentering from separation over 395 s.  Every number says
# where it came from: a seed section, or "chosen" = chosen, plausible for a vehicle of
# this class.  Angles in the aerodynamic derivatives are per radian; the preprocessor
# (`hybridsim preprocess runtapes/reentry/vehicle.yaml`) reduces these data to the
# time-varying coefficients K1..K26 of the small-perturbation equations at 1 s points.
kind: vehicle_data
title: delta-wing reusable booster, reentry from separation (stand-in for GDC/B-9U)
trajectory: trajectory.csv           # t, h, V, qbar, mach, alpha0, gamma0 every 5 s (make_trajectory.py)
update_interval: 1.0                 # s: one coefficient row per second (seed §5.3: 1 s update interval)
length: 395.0                        # s after separation (seed §6.2)
mass:
  m:    {value: 45000.0, unit: kg,     source: "chosen (booster at reentry, propellant spent); constant: seed §4.1 assumption 1"}
  S:    {value: 400.0,   unit: m^2,    source: "chosen (reference wing area of a delta booster)"}
  b:    {value: 30.0,    unit: m,      source: "chosen (span)"}
  c:    {value: 25.0,    unit: m,      source: "chosen (mean aerodynamic chord)"}
  I_x:  {value: 2.007e6, unit: kg m^2, source: "seed §6.2 hypothetical vehicle (I_x = 2.007e6)"}
  I_y:  {value: 1.41e7,  unit: kg m^2, source: "seed §6.2 hypothetical vehicle (I_y = 1.41e7)"}
  I_z:  {value: 1.33e7,  unit: kg m^2, source: "seed §6.2 hypothetical vehicle (I_z = 1.33e7)"}
  I_xz: {value: 2.0e5,   unit: kg m^2, source: "seed §6.2 hypothetical vehicle (I_xz = 0.2e6)"}
  g:    {value: 9.80665, unit: m/s^2,  source: "standard gravity"}
aero:                                # derivatives per radian against Mach (straight lines between)
  source: >-
    chosen, plausible for a delta-wing booster at high angle of attack: static pitch
    and yaw stability, surfaces shielded at hypersonic Mach (their effectiveness
    grows as Mach falls), so the APS dominates early and the surfaces late (seed §4.2)
  mach:      [1.5,    2.0,    3.0,    4.0,    6.0,    8.0,   10.0]
  C_L_alpha: [1.60,   1.50,   1.25,   1.05,   0.92,   0.86,   0.84]
  C_L_de:    [0.40,   0.34,   0.25,   0.18,   0.10,   0.05,   0.04]
  C_m_alpha: [-0.10,  -0.085, -0.065, -0.055, -0.045, -0.040, -0.040]
  C_m_q:     [-2.4,   -2.2,   -2.0,   -1.8,   -1.5,   -1.3,   -1.2]
  C_m_de:    [-0.120, -0.100, -0.075, -0.055, -0.030, -0.014, -0.012]
  C_Y_beta:  [-1.10,  -1.05,  -1.00,  -0.95,  -0.90,  -0.85,  -0.85]
  C_Y_dr:    [0.20,   0.16,   0.10,   0.06,   0.03,   0.015,  0.012]
  C_l_beta:  [-0.060, -0.065, -0.070, -0.075, -0.080, -0.080, -0.080]
  C_l_p:     [-0.70,  -0.65,  -0.60,  -0.55,  -0.50,  -0.45,  -0.45]
  C_l_r:     [0.50,   0.50,   0.45,   0.40,   0.35,   0.30,   0.30]
  C_n_beta:  [0.110,  0.105,  0.100,  0.090,  0.080,  0.070,  0.070]
  C_n_p:     [-0.50,  -0.45,  -0.40,  -0.35,  -0.30,  -0.25,  -0.25]
  C_n_r:     [-1.60,  -1.50,  -1.40,  -1.30,  -1.10,  -1.00,  -1.00]
  C_l_da:    [0.040,  0.034,  0.025,  0.018,  0.010,  0.005,  0.004]
  C_n_da:    [0.004,  0.003,  0.0025, 0.002,  0.001,  0.0005, 0.0004]
  C_l_dr:    [0.010,  0.008,  0.006,  0.004,  0.002,  0.001,  0.001]
  C_n_dr:    [-0.110, -0.090, -0.060, -0.040, -0.020, -0.010, -0.008]
surfaces:                            # first-order hydraulic actuators (seed Eqs. 4.2-7 to 4.2-9)
  elevon:  {max_deg: 20.0, rate_deg_s: 20.0, tau_s: 0.10, source: "chosen (typical hydraulic elevon; seed §4.4.3 names deflection and rate limits)"}
  aileron: {max_deg: 15.0, rate_deg_s: 20.0, tau_s: 0.10, source: "chosen (differential elevon)"}
  rudder:  {max_deg: 15.0, rate_deg_s: 20.0, tau_s: 0.10, source: "chosen"}
jets:                                # APS reaction jets: thrust per firing axis, lever arm, specific impulse
  roll:  {thrust_N: 2000.0, arm_m: 6.0,  source: "chosen (one pair at the wing tips fires per sense)"}
  pitch: {thrust_N: 3000.0, arm_m: 25.0, source: "chosen (nose/tail pair; gives L/I_y ~ 0.005 rad/s^2 as the seed's phase-plane example, §6.2)"}
  yaw:   {thrust_N: 3000.0, arm_m: 25.0, source: "chosen"}
  isp_s: {value: 290.0, source: "chosen (N2O4/MMH class thrusters)"}
  valve_delay_s: {value: 0.14, source: "seed §6.2 (0.14 s system time delay)"}
design:                              # requested closed-loop characteristics for 'synth gains' (seed §4.3)
  source: "chosen: bandwidth that grows with control power so that the gains stay practical (seed §7.2 recommends practical limits on synthesised gains)"
  zeta_sp: 0.7
  K_alpha_design: 1.5                # deg/deg: requested omega_sp^2 = -M_alpha + K_alpha_design |M_de|
  zeta_dr: 0.5
  omega_dr: 1.0
  T_spiral: 20.0
  T_roll: 1.0
