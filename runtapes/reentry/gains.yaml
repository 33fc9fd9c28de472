# Aerodynamic gain schedules of the reentry study (seed 000 §4.3, §5.2: the synthesised
# gains are the initial guesses fed to the digital simulation and the hybrid runs).
# Input: the preprocessor's coefficient table (stand-in vehicle, see vehicle.yaml).
#   hybridsim preprocess runtapes/reentry/vehicle.yaml      # -> coefficients.csv
#   hybridsim synth gains runtapes/reentry/gains.yaml       # -> aero_gains.csv
kind: gain_synthesis
title: reentry aero gains (stand-in booster)
table: coefficients.csv
longitudinal:          # alpha' = K1 a + q + K2 de ; q' = K3 a + K4 q + K5 de ; de = -K_alpha a - K_q q
  requested: {zeta_sp: 0.7, omega_sp: omega_sp}        # omega_sp^2 = -K3 + 1.5 |K5| (vehicle.yaml design)
  coefficients: {Z_alpha: K1, Z_q: 1.0, M_alpha: K3, M_q: K4}
  effectors:
    aero: {Z_delta: K2, M_delta: K5}
lateral:               # beta, p, r, phi; aileron da, rudder dr (yaw damper: K_beta_r = K_phi_r = 0)
  requested: {zeta_dr: 0.5, omega_dr: 1.0, T_spiral: 20.0, T_roll: 1.0}
  coefficients: {Y_beta: K7, Y_p: K8, Y_r: K9, Y_phi: K10, L_beta: K12, L_p: K13, L_r: K14,
                 N_beta: K17, N_p: K18, N_r: K19}
  effectors:
    aero: {Y_da: 0.0, L_da: K15, N_da: K20, Y_dr: K11, L_dr: K16, N_dr: K21}
  side_conditions:
    aero: {K_beta_r: 0.0, K_phi_r: 0.0}
output:
  tape: aero_gains.yaml
  csv: aero_gains.csv
  plot: figures/aero_gains.png
