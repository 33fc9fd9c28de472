# LQ optimal output feedback for helicopter sling-load positioning (seed 001),
# longitudinal axis, hover, 4000 kg load on a 7 m sling under a 16 t helicopter.
#   hybridsim synth outfb      runtapes/synth/sling_load_outfb.yaml
#   hybridsim synth outfb-grid runtapes/synth/sling_load_outfb.yaml
#
# Simplified linear model (a two-point "dumb-bell", seed Eq. 12; the AFCS
# holds pitch attitude, theta_H'' = -w^2 (theta_H - k_b delta_b) - 2 z w theta_H'):
#   x_H'  = u_H
#   u_H'  = X_u u_H - g theta_H + (m_L/m_H) g theta_P
#   theta_P'' = (g/l) theta_H - (X_u/l) u_H - (g/l)(1 + m_L/m_H) theta_P
# g = 9.81, m_L/m_H = 0.25, l = 7 m, X_u = -0.02 1/s, w = 2 rad/s, z = 0.7,
# k_b = 0.02 rad/cm (delta_b in cm of cyclic stick, AFCS authority about 3 cm).
# The pendulum mode is at 1.32 rad/s (Eq. 12), nearly undamped.
# Outputs are the seed's longitudinal set (Eq. 23): position, speed, load
# angle and rate - not the helicopter attitude, so this is output feedback.
kind: output_feedback
title: sling load, longitudinal positioning (hover)
states: [x_H, u_H, theta_H, q_H, theta_P, theta_P_dot]
inputs: [delta_b]
outputs: [x_H, u_H, theta_P, theta_P_dot]        # C selects these states
A:
  - [0, 1,         0,        0,    0,         0]
  - [0, -0.02,     -9.81,    0,    2.4525,    0]
  - [0, 0,         0,        1,    0,         0]
  - [0, 0,         -4.0,     -2.8, 0,         0]
  - [0, 0,         0,        0,    0,         1]
  - [0, 0.0028571, 1.4014286, 0,   -1.7517857, 0]
B:
  - [0]
  - [0]
  - [0]
  - [0.08]
  - [0]
  - [0]
weights:                                           # Wang & Surgenor (seed Eqs. 47, 48)
  max_outputs: {x_H: 1.0, theta_P: 0.1745}         # 1 m position, 10 deg load angle
  max_inputs: {delta_b: 3.0}                       # cm
  reference: x_H                                   # q[x_H] = 1
K_y0: [[-0.2, -2.0, -2.0, 5.0]]                    # stabilises A - B K_y0 C (seed Eq. 29)
armijo: {step: 1.0, grow: 1.5, shrink: 0.5, eps: 1.0e-4, max_iter: 50000}
grid:                                              # seed 001 Section 5: grid over weights
  axes:
    # theta_P max in [5, 20] deg  ->  q in [8.2, 131] (Eq. 50-51)
    - {name: q_theta_P, output: theta_P, values: [8.2, 16.4, 32.8, 65.7, 131.3]}
    # delta_b max in [2, 6] cm gives r in [0.028, 0.25] (Eqs. 52-54) for a 1 m reference; a
    # 20 m move asks far more than the 3 cm authority there, so the grid goes on to large r
    - {name: r_delta_b, input: delta_b, values: [0.25, 10.0, 100.0, 1000.0, 10000.0]}
  run:                                             # virtual flight test: move 20 m
    x0: {x_H: -20.0}
    authority: {delta_b: 3.0}                       # cm: AFCS authority (seed Eq. 52); more is rejected
    score: {x_H: 1.0, theta_P: 57.2958}            # Eq. 56: |dx| [m] + |theta_P| [deg]
    t_end: 80.0
    dt: 0.05
output:
  result: out/sling_load_outfb.json
  plot: out/sling_load_outfb_J.png
