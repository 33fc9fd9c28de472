# LQ optimal output feedback for the sling-load positioning (seed 001 Secs. 4-5),
# LONGITUDINAL weight grid: q77 (load angle theta_P) x r22 (longitudinal cyclic).
#   hybridsim synth outfb      runtapes/sling_load/positioning_long.yaml
#   hybridsim synth outfb-grid runtapes/sling_load/positioning_long.yaml --without theta_P,thetadot_P,phi_P,phidot_P --turbulence
# The plant is the stand-in model (sling_load.yaml, STAND-IN data) trimmed and linearised in
# hover with the 4 t container on the 7 m sling (hover.yaml); the load yaw about the swivel
# is left out of the design model (neutral at hover, not controllable: seed Sec. 3).
# Every grid controller is flown in the NONLINEAR problem (digital simulation): a 20 m
# positioning north (seed Sec. 5), scored by Eq. 56; a controller that drives the AFCS
# series actuator into its authority (+-3 cm / +-2 cm, seed Eq. 52) or rate limit is rejected.
kind: output_feedback
title: sling load positioning, longitudinal grid (hover, 4 t, 7 m)
plant:
  operating_point: hover.yaml
  states: [x_H, y_H, u_H, v_H, w_H, th_H, q_H, ph_H, p_H, ps_H, r_H, dx, dy, dz, du, dv, dw, db_s, da_s]
  inputs: [db, da]                  # the position controller acts on the cyclic (seed Eq. 55)
weights:
  # seed Eqs. 47-48: q11 = q33 = 1 (position); units m, m/s, deg, deg/s and cm of cyclic
  Q_y: [[1, 0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0, 0], [0, 0, 1, 0, 0, 0, 0, 0],
        [0, 0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 1, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0, 0],
        [0, 0, 0, 0, 0, 0, 1, 0], [0, 0, 0, 0, 0, 0, 0, 0]]
  R: [[1, 0], [0, 1]]               # r22 (db), r33 (da): lateral set to one (seed Sec. 5)
K_y0:                               # stabilises A - B K_y0 C (checked): position and speed only
  - [-0.1, -0.5, 0, 0, 0, 0, 0, 0]
  - [0, 0, 0.1, 0.5, 0, 0, 0, 0]
armijo: {step: 1.0e-3, grow: 1.5, shrink: 0.5, eps: 1.0e-3, max_iter: 3000}
grid:
  axes:
    # q77 in [0.06, 16] (seed Eq. 51); r22: the seed's Eq. 53 range [2.6, 41.5] and below it
    # down to its optimum 1.6 and further (its Fig. 10b close-up spans 0-2)
    - {name: q77, output: theta_P, values: [0.06, 0.35, 2.0, 16.0]}
    - {name: r22, input: db, values: [0.4, 1.6, 6.5, 41.5]}
  flight_test:
    gains:
      db: [K_b1, K_b2, K_b3, K_b4, K_b5, K_b6, K_b7, K_b8]
      da: [K_a1, K_a2, K_a3, K_a4, K_a5, K_a6, K_a7, K_a8]
    set: {X_trgt: 20.0, Y_trgt: 0.0}
    t_end: 60.0
    score:                          # seed Eq. 56: |dx| + |dy| [m] + |phi_P| + |theta_P| [deg]
      "x_H - X_trgt": 1.0
      "y_H - Y_trgt": 1.0
      ph_P: 1.0                     # lateral pendulum angle [deg] (a define of the problem)
      th_P: 1.0                     # longitudinal pendulum angle [deg]
    limits:
      db_s: {authority: 3.0, rate: 5.0}
      da_s: {authority: 2.0, rate: 5.0}
    turbulence:                     # seed Fig. 13: position hold with the best controller (--turbulence)
      inputs: [u_g, v_g, w_g]       # gusts on the helicopter and the load (seed Eq. 14)
      levels: {weak: 0.5, normal: 1.0, medium: 2.0, strong: 3.0}   # sigma m/s, chosen
      tau: 2.0                      # s, chosen gust correlation time (Gauss-Markov; hover)
      seed: 14
      set: {X_trgt: 0.0, Y_trgt: 0.0}
      position: ["x_H + dx - X_trgt", "y_H + dy - Y_trgt"]         # load position error [m]
      t_end: 60.0
output:
  result: ../../out/sling_load/positioning_long.json
  plot: ../../out/sling_load/positioning_long_J.png
