# Gain-schedule synthesis (seed 000 §4.3, the "Synthesis" program) for a
# reentry-like linear time-varying airframe.  At every table point the gains
# that give the requested closed-loop roots are computed for the aerodynamic
# surfaces (set 'aero') and for the linearised APS jets (set 'aps', Eqs.
# 4.2-15 to 4.2-17, effectiveness scaled to the surfaces' maxima).
#   hybridsim synth gains runtapes/synth/reentry_gains.yaml
kind: gain_synthesis
title: reentry gain schedule
table: reentry_coefficients.csv        # column t [s] plus coefficient columns

longitudinal:                          # alpha' = Z_alpha a + Z_q q + Z_delta d ; q' = M_alpha a + M_q q + M_delta d
  requested: {zeta_sp: 0.7, omega_sp: 1.5}
  effectors:
    aero: {Z_delta: Z_de, M_delta: M_de}      # elevon
    aps:  {Z_delta: 0.0,  M_delta: M_aps}     # pitch jets

lateral:                               # states beta, p, r, phi; roll effector da, yaw effector dr
  requested: {zeta_dr: 0.5, omega_dr: 1.2, T_spiral: 20.0, T_roll: 0.6}
  effectors:
    aero: {Y_da: 0.0, L_da: L_da, N_da: N_da, Y_dr: Y_dr, L_dr: L_dr, N_dr: N_dr}   # aileron, rudder
    aps:  {Y_da: 0.0, L_da: 1.0,  N_da: 0.05, Y_dr: 0.0,  L_dr: 0.1,  N_dr: -0.8}   # roll, yaw jets
  side_conditions:                     # the seed's two additional conditions: fix two gains of one surface
    aero: {K_beta_r: 0.0, K_phi_r: 0.0}
    aps:  {K_beta_r: 0.0, K_phi_r: 0.0}

output:
  tape: out/reentry_gains.yaml         # kind: coefficient_tables (DAC tables, optimiser start guesses)
  csv: out/reentry_gains.csv
  plot: out/reentry_gains.png
