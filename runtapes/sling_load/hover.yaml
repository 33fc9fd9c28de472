# Operating point of the sling-load study (seed 001): trim and linearisation.
#   hybridsim trim      runtapes/sling_load/hover.yaml
#   hybridsim linearize runtapes/sling_load/hover.yaml
#   hybridsim modes     runtapes/sling_load/hover.yaml
# The reference flight case of the seed's design (Sec. 5): hover, 4 t container, 7 m
# sling, 16 t helicopter.  STAND-IN model data: see sling_load.yaml.
kind: operating_point
title: sling load, hover, 4000 kg, 7 m
problem: sling_load.yaml
set: {V_kt: 0.0, m_L: 4000.0, l_S: 7.0}
states: {u_H: V, dz: l_S}
trim:
  free: {th_H: 0.0, ph_H: 0.0, dx: 0.0, dy: 0.0, dz: l_S, dc_trim: 60.0, db_trim: 0.0,
         da_trim: 0.0, dp_trim: 0.0, th_ref: 0.0, ph_ref: 0.0}
  residuals: [u_H, v_H, w_H, q_H, p_H, r_H, du, dv, dw, db_s, da_s]
  tolerance: 1.0e-8
linearize:
  # the load yaw about the swivel is neutral at hover (seed Sec. 3) and is analysed by
  # 'modes' with all states; this list is the full state
  states: [x_H, y_H, u_H, v_H, w_H, th_H, q_H, ph_H, p_H, ps_H, r_H,
           dx, dy, dz, du, dv, dw, ps_L, r_L, db_s, da_s]
  inputs: {dc: dc_u, db: db_u, da: da_u, dp: dp_u}     # seed Eq. 6
  outputs:                                              # seed Eq. 23 (units m, m/s, deg, deg/s)
    dx_H: "x_H - X_trgt"
    dxdot_H: "u_H"
    dy_H: "y_H - Y_trgt"
    dydot_H: "v_H"
    phi_P: ph_P                   # the problem's defines: pendulum angles [deg] and rates
    phidot_P: ph_Pd
    theta_P: th_P
    thetadot_P: th_Pd
  partition:                                            # seed Eq. 8: helicopter, rod, load
    helicopter: [x_H, y_H, u_H, v_H, w_H, th_H, q_H, ph_H, p_H, ps_H, r_H, db_s, da_s]
    rod: [ps_L, r_L]
    load: [dx, dy, dz, du, dv, dw]
modes:
  classes:                                              # Table 1 style
    pendulum: [dx, dy, du, dv]
    sling (vertical): [dz, dw, w_H]
    rigid-body: [x_H, y_H, u_H, v_H, th_H, q_H, ph_H, p_H, ps_H, r_H]
    swivel (rod): [ps_L, r_L]
    AFCS: [db_s, da_s]
  expected: {pendulum: "sqrt(g/l_S*(1 + m_L/m_H))"}    # seed Eq. 12 (dumb-bell)
output: ../../out/sling_load
