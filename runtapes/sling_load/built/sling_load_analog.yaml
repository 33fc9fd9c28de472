# Run tape written by 'hybridsim tape build' — rebuild it from the problem file.
runtape: 1
name: helicopter sling load (stand-in data)
description: 'built by ''hybridsim tape build'' from sling_load_analog.yaml: Stand-in heavy helicopter
  with a 2.4 m container on an elastic sling, AFCS attitude hold with series-actuator authority and rate
  limits, LQ output-feedback position controller gains K_b*, K_a* (zero: controller off).'
patchboard: ../../../patchboards/auto/sling_load_analog.yaml
time_scale: 10.0
pots:
  k_x_H_negu_H: 0.2
  k_y_H_negv_H: 0.25
  k_negu_H_aH_x: 0.125
  k_negw_H_aH_z: 0.4
  k_th_H_negq_H: 0.1666666667
  k_negq_H_m_fMu_Va_ua: 0.2
  M_db: 0.36
  k_ph_H_negp_H: 0.1666666667
  k_negp_H_negva: 0.6
  k_negp_H_m_fLp_Va_p_H: 0.25
  L_da: 0.6
  k_r_H_negva: 0.25
  k_r_H_r_H: 0.14
  k_r_H_fn: 0.0025947549
  k_dz_negdw: 0.5714285714
  k_negdu_negm_VL_uL: 0.009261
  k_negdu_negd_m_dx_F_S_Ls: 0.8838834765
  k_negdu_negaH_x: 0.2
  k_dv_m_VL_vL: 0.0046305
  k_dv_d_m_dy_F_S_Ls: 0.8838834765
  k_dv_aH_y: 0.2
  k_dw_m_VL_wL: 4.6305e-05
  k_dw_d_m_dz_F_S_Ls: 0.1546796084
  g: 0.04905
  k_dw_aH_z: 0.1
  k_negps_L_r_L: 0.625
  k_r_L_negm_ub_ub_fCN_fatan_d_vb_sqrt_s18: 0.01378125
  k_r_L_negm_fCN_fatan_d_vb_sqrt_s18_vb_vb: 0.01378125
  k_db_s_neglim_s24: 0.6383333333
  k_ua_negu_H: 0.8
  k_ua_negfn: 0.1
  k_va_negfn_2: 0.1
  k_wa_negw_H: 0.5
  k_negs4_m_wa_wa: 0.1
  k_s5_negm_dx_dx: 0.125
  k_s5_negm_dy_dy: 0.125
  k_s5_negm_dz_dz: 0.6125
  k_s6_negm_dw_dz: 0.28
  c_S: 0.2036285861
  d_S: 0.001703679
  k_F_S_negmax0_s7: 0.992152
  k_aH_x_ua: 0.02
  k_aH_x_m_Va_ua: 0.0006052797
  k_aH_x_negd_m_dx_F_S_Ls: 0.1104854346
  k_aH_y_va: 0.05
  k_aH_y_m_Va_va: 0.0018158391
  k_aH_y_negd_m_dy_F_S_Ls: 0.1104854346
  k_aH_z_negm_fZw_Va_wa: 0.025
  k_aH_z_negref: 0.4905
  k_aH_z_negd_m_dz_F_S_Ls: 0.386699021
  k_uL_negu_H: 0.8
  k_uL_negdu: 0.5
  k_uL_negfn: 0.1
  k_vL_negv_H: 0.2
  k_vL_negfn_2: 0.2
  k_wL_negw_H: 0.25
  k_wL_negfn_3: 0.5
  k_negs15_m_uL_uL: 0.4
  k_negs15_m_wL_wL: 0.16
  k_negvb_negm_fsin_ps_L_uL: 0.2
  k_negub_m_fcos_ps_L_uL: 0.2
  k_s18_negref: 0.01
  k_s27_negvb: 0.1
  k_s19_negm_dy_dy: 0.125
  k_s19_negm_dz_dz: 0.6125
  k_s20_negm_dw_dy: 0.2864789
  k_s20_m_dv_dz: 0.501338075
  k_s28_negdx: 0.5
  k_s21_negm_dx_dx: 0.125
  k_s21_negm_dz_dz: 0.6125
  k_s22_negm_du_dz: 0.501338075
  k_s22_m_dw_dx: 0.2864789
  K_th: 0.1044908616
  k_negs23_fn_2: 0.0522193211
  k_s24_db_s: 0.1566579634
  K_ph: 0.2448979592
  k_negs25_fn_3: 0.1360544218
  k_s26_neglim_s25: 0.3675
ics:
  x_H: 0.025
  y_H: -0.025
  negu_H: -0.025
  negv_H: 0.15
  negw_H: -0.06
  th_H: 0.1
  negq_H: -0.04
  ph_H: -0.0666666666667
  negp_H: -0.06
  ps_H: 0.1
  r_H: 0.05
  dx: 0.16
  dy: -0.12
  dz: 0.2
  negdu: -0.06
  dv: 0.05
  dw: 0.025
  negps_L: -0.09375
  r_L: 0.05
  db_s: 0.166666666667
  da_s: -0.2
params:
  x_H:
    rate: 10.0
  y_H:
    rate: 1.0
  negu_H:
    rate: 1.0
  negv_H:
    rate: 1.0
  negw_H:
    rate: 10.0
  th_H:
    rate: 10.0
  negq_H:
    rate: 1.0
  ph_H:
    rate: 10.0
  negp_H:
    rate: 10.0
  ps_H:
    rate: 1.0
  r_H:
    rate: 10.0
  dx:
    rate: 1.0
  dy:
    rate: 1.0
  dz:
    rate: 1.0
  negdu:
    rate: 10.0
  dv:
    rate: 10.0
  dw:
    rate: 1000.0
  negps_L:
    rate: 1.0
  r_L:
    rate: 1.0
  db_s:
    rate: 100.0
  da_s:
    rate: 10.0
dacs: {}
run:
  length: 20.0
  step: 0.002
  interrupt: 0.1
  method: rk4
  record_every: 10
  record:
  - x_H
  - y_H
  - negu_H
  - negv_H
  - negw_H
  - th_H
  - negq_H
  - ph_H
  - negp_H
  - ps_H
  - r_H
  - dx
  - dy
  - dz
  - negdu
  - dv
  - dw
  - negps_L
  - r_L
  - db_s
  - da_s
output: ../../../out/sling_load_analog
problem: ../sling_load_analog.yaml
scaling:
  margin: 1.2
  maxima:
    x_H:
      max: 40.0
      from: given
      unit: m
    y_H:
      max: 40.0
      from: given
      unit: m
    u_H:
      max: 80.0
      from: given
      unit: m/s
    v_H:
      max: 10.0
      from: given
      unit: m/s
    w_H:
      max: 5.0
      from: given
      unit: m/s
    th_H:
      max: 0.3
      from: given
      unit: rad
    q_H:
      max: 0.5
      from: given
      unit: rad/s
    ph_H:
      max: 0.3
      from: given
      unit: rad
    p_H:
      max: 0.5
      from: given
      unit: rad/s
    ps_H:
      max: 0.2
      from: given
      unit: rad
    r_H:
      max: 0.2
      from: given
      unit: rad/s
    dx:
      max: 5.0
      from: given
      unit: m
    dy:
      max: 5.0
      from: given
      unit: m
    dz:
      max: 35.0
      from: given
      unit: m
    du:
      max: 5.0
      from: given
      unit: m/s
    dv:
      max: 5.0
      from: given
      unit: m/s
    dw:
      max: 2.0
      from: given
      unit: m/s
    ps_L:
      max: 3.2
      from: given
      unit: rad
    r_L:
      max: 2.0
      from: given
      unit: rad/s
    db_s:
      max: 3.0
      from: given
      unit: cm
    da_s:
      max: 2.0
      from: given
      unit: cm
  signals:
    x_H:
      represents: x_H
      scale: 40.0
      from: max of x_H
    y_H:
      represents: y_H
      scale: 40.0
      from: max of y_H
    negu_H:
      represents: -u_H
      scale: 80.0
      from: max of u_H
    negv_H:
      represents: -v_H
      scale: 10.0
      from: max of v_H
    negw_H:
      represents: -w_H
      scale: 5.0
      from: max of w_H
    th_H:
      represents: th_H
      scale: 0.3
      from: max of th_H
    negq_H:
      represents: -q_H
      scale: 0.5
      from: max of q_H
    ph_H:
      represents: ph_H
      scale: 0.3
      from: max of ph_H
    negp_H:
      represents: -p_H
      scale: 0.5
      from: max of p_H
    ps_H:
      represents: ps_H
      scale: 0.2
      from: max of ps_H
    r_H:
      represents: r_H
      scale: 0.2
      from: max of r_H
    dx:
      represents: dx
      scale: 5.0
      from: max of dx
    dy:
      represents: dy
      scale: 5.0
      from: max of dy
    dz:
      represents: dz
      scale: 35.0
      from: max of dz
    negdu:
      represents: -du
      scale: 5.0
      from: max of du
    dv:
      represents: dv
      scale: 5.0
      from: max of dv
    dw:
      represents: dw
      scale: 2.0
      from: max of dw
    negps_L:
      represents: -ps_L
      scale: 3.2
      from: max of ps_L
    r_L:
      represents: r_L
      scale: 2.0
      from: max of r_L
    db_s:
      represents: db_s
      scale: 3.0
      from: max of db_s
    da_s:
      represents: da_s
      scale: 2.0
      from: max of da_s
    negth_H:
      represents: -(th_H)
      scale: 0.3
      from: max of th_H
    negph_H:
      represents: -(ph_H)
      scale: 0.3
      from: max of ph_H
    negr_H:
      represents: -(r_H)
      scale: 0.2
      from: max of r_H
    negdx:
      represents: -(dx)
      scale: 5.0
      from: max of dx
    negdy:
      represents: -(dy)
      scale: 5.0
      from: max of dy
    negdz:
      represents: -(dz)
      scale: 35.0
      from: max of dz
    negdv:
      represents: -(dv)
      scale: 5.0
      from: max of dv
    negdw:
      represents: -(dw)
      scale: 2.0
      from: max of dw
    negm_dx_dx:
      represents: -(dx*dx)
      scale: 25.0
      from: given
    negm_dy_dy:
      represents: -(dy*dy)
      scale: 25.0
      from: given
    negm_dz_dz:
      represents: -(dz*dz)
      scale: 1225.0
      from: given
    negm_du_dx:
      represents: -(du*dx)
      scale: 25.0
      from: given
    negm_dv_dy:
      represents: -(dv*dy)
      scale: 25.0
      from: given
    negm_dw_dz:
      represents: -(dw*dz)
      scale: 70.0
      from: given
    negm_dw_dy:
      represents: -(dw*dy)
      scale: 10.0
      from: given
    m_dv_dz:
      represents: dv*dz
      scale: 175.0
      from: given
    negm_du_dz:
      represents: -(du*dz)
      scale: 175.0
      from: given
    m_dw_dx:
      represents: dw*dx
      scale: 10.0
      from: given
    d_dy_dz:
      represents: dy/dz
      scale: 0.142857142857
      from: given
    negfsin_th_H:
      represents: -sin(th_H)
      scale: 0.5
      from: given
    negfsin_ph_H:
      represents: -sin(ph_H)
      scale: 0.5
      from: given
    negfcos_th_H:
      represents: -cos(th_H)
      scale: 1.0
      from: given
    m_fcos_th_H_fsin_ph_H:
      represents: cos(th_H)*sin(ph_H)
      scale: 0.5
      from: given
    fcos_ph_H:
      represents: cos(ph_H)
      scale: 1.0
      from: given
    negm_fcos_ph_H_fcos_th_H:
      represents: -(cos(ph_H)*cos(th_H))
      scale: 1.0
      from: given
    fsin_ps_L:
      represents: sin(ps_L)
      scale: 1.0
      from: given
    fcos_ps_L:
      represents: cos(ps_L)
      scale: 1.0
      from: given
    fatan_d_dy_dz:
      represents: atan(-(dy/dz))
      scale: 0.2
      from: given
    negfn:
      represents: u_g
      scale: 1.0
      from: given
    negfn_2:
      represents: v_g
      scale: 1.0
      from: given
    negfn_3:
      represents: w_g
      scale: 1.0
      from: given
    fn:
      represents: -T_dc*(dc_trim + dc_u)/m_H
      scale: 20.0
      from: given
    negm_fsin_th_H_fn:
      represents: -(sin(th_H)*(-T_dc*(dc_trim + dc_u)/m_H))
      scale: 10.0
      from: given
    m_fn_fcos_th_H_fsin_ph_H:
      represents: (-T_dc*(dc_trim + dc_u)/m_H)*(cos(th_H)*sin(ph_H))
      scale: 10.0
      from: given
    negm_fn_fcos_ph_H_fcos_th_H:
      represents: -((-T_dc*(dc_trim + dc_u)/m_H)*(cos(ph_H)*cos(th_H)))
      scale: 20.0
      from: given
    fn_2:
      represents: K_th*th_ref + db_u + db_t - (-K_b1*X_trgt - K_b3*Y_trgt)
      scale: 1.0
      from: given
    fn_3:
      represents: K_ph*ph_ref + da_u + da_t - (-K_a1*X_trgt - K_a3*Y_trgt)
      scale: 1.0
      from: given
    negref:
      represents: '-1'
      scale: 1.0
      from: given
    ua:
      represents: ua
      scale: 10.0
      from: given
    m_ua_ua:
      represents: ua*ua
      scale: 100.0
      from: given
    va:
      represents: va
      scale: 10.0
      from: given
    negva:
      represents: -(va)
      scale: 10.0
      from: as 'va'
    m_va_va:
      represents: va*va
      scale: 100.0
      from: given
    wa:
      represents: wa
      scale: 1.0
      from: given
    m_wa_wa:
      represents: wa*wa
      scale: 1.0
      from: given
    negs4:
      represents: -(ua*ua + va*va + wa*wa)
      scale: 10.0
      from: given
    s4:
      represents: -(-(ua*ua + va*va + wa*wa))
      scale: 10.0
      from: as 'negs4'
    Va:
      represents: Va
      scale: 3.16227766017
      from: given
    m_Va_ua:
      represents: Va*ua
      scale: 31.6227766017
      from: given
    m_Va_va:
      represents: Va*va
      scale: 31.6227766017
      from: given
    negfZw_Va:
      represents: -table(Zw, Va)
      scale: 0.5
      from: given
    negm_fZw_Va_wa:
      represents: -(table(Zw, Va)*wa)
      scale: 0.5
      from: given
    fMu_Va:
      represents: table(Mu, Va)
      scale: 0.01
      from: given
    m_fMu_Va_ua:
      represents: table(Mu, Va)*ua
      scale: 0.1
      from: given
    negfMq_Va:
      represents: -table(Mq, Va)
      scale: 1.0
      from: given
    m_fMq_Va_q_H:
      represents: table(Mq, Va)*q_H
      scale: 0.5
      from: given
    negfLp_Va:
      represents: -table(Lp, Va)
      scale: 2.5
      from: given
    m_fLp_Va_p_H:
      represents: table(Lp, Va)*p_H
      scale: 1.25
      from: given
    s5:
      represents: dx*dx + dy*dy + dz*dz
      scale: 200.0
      from: given
    Ls:
      represents: Ls
      scale: 14.1421356237
      from: given
    s6:
      represents: du*dx + dv*dy + dw*dz
      scale: 25.0
      from: given
    Lrate:
      represents: Lrate
      scale: 1.76776695297
      from: given
    negs7:
      represents: -(c_S*Ls - c_S*l_0 + d_S*Lrate)
      scale: 4960760.0
      from: given
    negmax0_s7:
      represents: -max(c_S*Ls - c_S*l_0 + d_S*Lrate, 0)
      scale: 4960760.0
      from: given
    F_S:
      represents: F_S
      scale: 500000.0
      from: given
    negm_dx_F_S:
      represents: -(dx*F_S)
      scale: 2500000.0
      from: given
    m_dy_F_S:
      represents: dy*F_S
      scale: 2500000.0
      from: given
    m_dz_F_S:
      represents: dz*F_S
      scale: 17500000.0
      from: given
    negd_m_dx_F_S_Ls:
      represents: -((dx*F_S)/Ls)
      scale: 176776.695297
      from: given
    d_m_dy_F_S_Ls:
      represents: (dy*F_S)/Ls
      scale: 176776.695297
      from: given
    negd_m_dy_F_S_Ls:
      represents: -((dy*F_S)/Ls)
      scale: 176776.695297
      from: as 'd_m_dy_F_S_Ls'
    d_m_dz_F_S_Ls:
      represents: (dz*F_S)/Ls
      scale: 1237436.86708
      from: given
    negd_m_dz_F_S_Ls:
      represents: -((dz*F_S)/Ls)
      scale: 1237436.86708
      from: as 'd_m_dz_F_S_Ls'
    aH_x:
      represents: aH_x
      scale: 10.0
      from: given
    negaH_x:
      represents: -(aH_x)
      scale: 10.0
      from: as 'aH_x'
    aH_y:
      represents: aH_y
      scale: 10.0
      from: given
    aH_z:
      represents: aH_z
      scale: 20.0
      from: given
    uL:
      represents: uL
      scale: 10.0
      from: given
    neguL:
      represents: -(uL)
      scale: 10.0
      from: as 'uL'
    m_uL_uL:
      represents: uL*uL
      scale: 100.0
      from: given
    negm_fsin_ps_L_uL:
      represents: -(sin(ps_L)*uL)
      scale: 10.0
      from: given
    m_fcos_ps_L_uL:
      represents: cos(ps_L)*uL
      scale: 10.0
      from: given
    vL:
      represents: vL
      scale: 5.0
      from: given
    m_vL_vL:
      represents: vL*vL
      scale: 25.0
      from: given
    m_fcos_ps_L_vL:
      represents: cos(ps_L)*vL
      scale: 5.0
      from: given
    m_fsin_ps_L_vL:
      represents: sin(ps_L)*vL
      scale: 5.0
      from: given
    wL:
      represents: wL
      scale: 2.0
      from: given
    m_wL_wL:
      represents: wL*wL
      scale: 4.0
      from: given
    negs15:
      represents: -(uL*uL + vL*vL + wL*wL)
      scale: 25.0
      from: given
    s15:
      represents: -(-(uL*uL + vL*vL + wL*wL))
      scale: 25.0
      from: as 'negs15'
    VL:
      represents: VL
      scale: 5.0
      from: given
    negm_VL_uL:
      represents: -(VL*uL)
      scale: 50.0
      from: given
    m_VL_vL:
      represents: VL*vL
      scale: 25.0
      from: given
    m_VL_wL:
      represents: VL*wL
      scale: 10.0
      from: given
    negvb:
      represents: -vb
      scale: 5.0
      from: given
    negub:
      represents: -ub
      scale: 5.0
      from: given
    m_ub_ub:
      represents: ub*ub
      scale: 25.0
      from: given
    negm_ub_ub:
      represents: -(ub*ub)
      scale: 25.0
      from: as 'm_ub_ub'
    s18:
      represents: ub*ub + 0.25
      scale: 25.0
      from: given
    sqrt_s18:
      represents: sqrt(ub*ub + 0.25)
      scale: 5.0
      from: given
    s27:
      represents: vb
      scale: 50.0
      from: given
    d_vb_sqrt_s18:
      represents: vb/sqrt(ub*ub + 0.25)
      scale: 10.0
      from: given
    fatan_d_vb_sqrt_s18:
      represents: atan((vb/sqrt(ub*ub + 0.25)))
      scale: 2.0
      from: given
    negfCN_fatan_d_vb_sqrt_s18:
      represents: -table(CN, 57.29578*atan((vb/sqrt(ub*ub + 0.25))))
      scale: 0.05
      from: given
    negm_ub_ub_fCN_fatan_d_vb_sqrt_s18:
      represents: -((ub*ub)*table(CN, 57.29578*atan((vb/sqrt(ub*ub + 0.25)))))
      scale: 1.25
      from: given
    m_fCN_fatan_d_vb_sqrt_s18_vb:
      represents: table(CN, 57.29578*atan((vb/sqrt(ub*ub + 0.25))))*vb
      scale: 0.25
      from: given
    negm_fCN_fatan_d_vb_sqrt_s18_vb_vb:
      represents: -((table(CN, 57.29578*atan((vb/sqrt(ub*ub + 0.25))))*vb)*vb)
      scale: 1.25
      from: given
    s19:
      represents: dy*dy + dz*dz
      scale: 200.0
      from: given
    s20:
      represents: 57.29578*dw*dy - 57.29578*dv*dz
      scale: 2000.0
      from: given
    ph_Pd:
      represents: ph_Pd
      scale: 10.0
      from: given
    s28:
      represents: dx
      scale: 10.0
      from: given
    d_dx_dz:
      represents: dx/dz
      scale: 0.285714285714
      from: given
    fatan_d_dx_dz:
      represents: atan((dx/dz))
      scale: 0.5
      from: given
    s21:
      represents: dx*dx + dz*dz
      scale: 200.0
      from: given
    s22:
      represents: 57.29578*du*dz - 57.29578*dw*dx
      scale: 2000.0
      from: given
    th_Pd:
      represents: th_Pd
      scale: 10.0
      from: given
    negs23:
      represents: -(-K_th*th_H + K_th*th_ref + db_u + db_t - (-K_b1*X_trgt - K_b3*Y_trgt) - K_q*q_H -
        K_b1*x_H - K_b2*u_H - K_b3*y_H - K_b4*v_H - 57.29578*K_b5*atan(-(dy/dz)) - K_b6*ph_Pd - 57.29578*K_b7*atan((dx/dz))
        - K_b8*th_Pd)
      scale: 19.15
      from: given
    neglim_s23:
      represents: -limit(-K_th*th_H + K_th*th_ref + db_u + db_t - (-K_b1*X_trgt - K_b3*Y_trgt) - K_q*q_H
        - K_b1*x_H - K_b2*u_H - K_b3*y_H - K_b4*v_H - 57.29578*K_b5*atan(-(dy/dz)) - K_b6*ph_Pd - 57.29578*K_b7*atan((dx/dz))
        - K_b8*th_Pd, -auth_b, auth_b)
      scale: 19.15
      from: given
    s24:
      represents: 1/tau_s*limit(-K_th*th_H + K_th*th_ref + db_u + db_t - (-K_b1*X_trgt - K_b3*Y_trgt)
        - K_q*q_H - K_b1*x_H - K_b2*u_H - K_b3*y_H - K_b4*v_H - 57.29578*K_b5*atan(-(dy/dz)) - K_b6*ph_Pd
        - 57.29578*K_b7*atan((dx/dz)) - K_b8*th_Pd, -auth_b, auth_b) - 1/tau_s*db_s
      scale: 191.5
      from: given
    negs24:
      represents: -(1/tau_s*limit(-K_th*th_H + K_th*th_ref + db_u + db_t - (-K_b1*X_trgt - K_b3*Y_trgt)
        - K_q*q_H - K_b1*x_H - K_b2*u_H - K_b3*y_H - K_b4*v_H - 57.29578*K_b5*atan(-(dy/dz)) - K_b6*ph_Pd
        - 57.29578*K_b7*atan((dx/dz)) - K_b8*th_Pd, -auth_b, auth_b) - 1/tau_s*db_s)
      scale: 191.5
      from: as 's24'
    neglim_s24:
      represents: -limit(1/tau_s*limit(-K_th*th_H + K_th*th_ref + db_u + db_t - (-K_b1*X_trgt - K_b3*Y_trgt)
        - K_q*q_H - K_b1*x_H - K_b2*u_H - K_b3*y_H - K_b4*v_H - 57.29578*K_b5*atan(-(dy/dz)) - K_b6*ph_Pd
        - 57.29578*K_b7*atan((dx/dz)) - K_b8*th_Pd, -auth_b, auth_b) - 1/tau_s*db_s, -rate_b, rate_b)
      scale: 191.5
      from: given
    negs25:
      represents: -(-K_ph*ph_H + K_ph*ph_ref + da_u + da_t - (-K_a1*X_trgt - K_a3*Y_trgt) - K_p*p_H -
        K_a1*x_H - K_a2*u_H - K_a3*y_H - K_a4*v_H - 57.29578*K_a5*atan(-(dy/dz)) - K_a6*ph_Pd - 57.29578*K_a7*atan((dx/dz))
        - K_a8*th_Pd)
      scale: 7.35
      from: given
    neglim_s25:
      represents: -limit(-K_ph*ph_H + K_ph*ph_ref + da_u + da_t - (-K_a1*X_trgt - K_a3*Y_trgt) - K_p*p_H
        - K_a1*x_H - K_a2*u_H - K_a3*y_H - K_a4*v_H - 57.29578*K_a5*atan(-(dy/dz)) - K_a6*ph_Pd - 57.29578*K_a7*atan((dx/dz))
        - K_a8*th_Pd, -auth_a, auth_a)
      scale: 7.35
      from: given
    s26:
      represents: 1/tau_s*limit(-K_ph*ph_H + K_ph*ph_ref + da_u + da_t - (-K_a1*X_trgt - K_a3*Y_trgt)
        - K_p*p_H - K_a1*x_H - K_a2*u_H - K_a3*y_H - K_a4*v_H - 57.29578*K_a5*atan(-(dy/dz)) - K_a6*ph_Pd
        - 57.29578*K_a7*atan((dx/dz)) - K_a8*th_Pd, -auth_a, auth_a) - 1/tau_s*da_s
      scale: 20.0
      from: given
    negs26:
      represents: -(1/tau_s*limit(-K_ph*ph_H + K_ph*ph_ref + da_u + da_t - (-K_a1*X_trgt - K_a3*Y_trgt)
        - K_p*p_H - K_a1*x_H - K_a2*u_H - K_a3*y_H - K_a4*v_H - 57.29578*K_a5*atan(-(dy/dz)) - K_a6*ph_Pd
        - 57.29578*K_a7*atan((dx/dz)) - K_a8*th_Pd, -auth_a, auth_a) - 1/tau_s*da_s)
      scale: 20.0
      from: as 's26'
    neglim_s26:
      represents: -limit(1/tau_s*limit(-K_ph*ph_H + K_ph*ph_ref + da_u + da_t - (-K_a1*X_trgt - K_a3*Y_trgt)
        - K_p*p_H - K_a1*x_H - K_a2*u_H - K_a3*y_H - K_a4*v_H - 57.29578*K_a5*atan(-(dy/dz)) - K_a6*ph_Pd
        - 57.29578*K_a7*atan((dx/dz)) - K_a8*th_Pd, -auth_a, auth_a) - 1/tau_s*da_s, -rate_a, rate_a)
      scale: 20.0
      from: given
  rates:
    x_H: 10.0
    y_H: 1.0
    negu_H: 1.0
    negv_H: 1.0
    negw_H: 10.0
    th_H: 10.0
    negq_H: 1.0
    ph_H: 10.0
    negp_H: 10.0
    ps_H: 1.0
    r_H: 10.0
    dx: 1.0
    dy: 1.0
    dz: 1.0
    negdu: 10.0
    dv: 10.0
    dw: 1000.0
    negps_L: 1.0
    r_L: 1.0
    db_s: 100.0
    da_s: 10.0
  equations:
  - d[x_H]/40/dt = -(10/10)·(10·0.2000·[-u_H]/80)      x_H
  - d[y_H]/40/dt = -(1/10)·(10·0.2500·[-v_H]/10)      y_H
  - d[-u_H]/80/dt = -(1/10)·(10·0.1250·[aH_x]/10)      negu_H
  - d[-v_H]/10/dt = -(1/10)·(10·[aH_y]/10)      negv_H
  - d[-w_H]/5/dt = -(10/10)·(10·0.4000·[aH_z]/20)      negw_H
  - d[th_H]/0.3/dt = -(10/10)·(10·0.1667·[-q_H]/0.5)      th_H
  - d[-q_H]/0.5/dt = -(1/10)·(10·0.2000·[table(Mu, Va)*ua]/0.1 + 10·[table(Mq, Va)*q_H]/0.5 + 10·0.3600·[db_s]/3)      negq_H
  - d[ph_H]/0.3/dt = -(10/10)·(10·0.1667·[-p_H]/0.5)      ph_H
  - d[-p_H]/0.5/dt = -(10/10)·(0.6000·[-(va)]/10 + 10·0.2500·[table(Lp, Va)*p_H]/1.25 + 0.6000·[da_s]/2)      negp_H
  - d[ps_H]/0.2/dt = -(1/10)·(10·[-(r_H)]/0.2)      ps_H
  - d[r_H]/0.2/dt = -(10/10)·(0.2500·[-(va)]/10 + 10·0.1400·[r_H]/0.2 + 0.0026·[-T_dc*(dc_trim + dc_u)/m_H]/20
    + [ps_H]/0.2)      r_H
  - d[dx]/5/dt = -(1/10)·(10·[-du]/5)      dx
  - d[dy]/5/dt = -(1/10)·(10·[-(dv)]/5)      dy
  - d[dz]/35/dt = -(1/10)·(0.5714·[-(dw)]/2)      dz
  - d[-du]/5/dt = -(10/10)·(0.0093·[-(VL*uL)]/50 + 10·0.8839·[-((dx*F_S)/Ls)]/1.768e+05 + 10·0.2000·[-(aH_x)]/10)      negdu
  - d[dv]/5/dt = -(10/10)·(0.0046·[VL*vL]/25 + 10·0.8839·[(dy*F_S)/Ls]/1.768e+05 + 10·0.2000·[aH_y]/10)      dv
  - d[dw]/2/dt = -(1000/10)·(0.0000·[VL*wL]/10 + 10·0.1547·[(dz*F_S)/Ls]/1.237e+06 + 0.0491·[-1]/1 + 0.1000·[aH_z]/20)      dw
  - d[-ps_L]/3.2/dt = -(1/10)·(10·0.6250·[r_L]/2)      negps_L
  - d[r_L]/2/dt = -(1/10)·(0.0138·[-((ub*ub)*table(CN, 57.29578*atan((vb/sqrt(ub*ub + 0.25)))))]/1.25
    + 0.0138·[-((table(CN, 57.29578*atan((vb/sqrt(ub*ub + 0.25))))*vb)*vb)]/1.25 + [r_L]/2)      r_L
  - d[db_s]/3/dt = -(100/10)·(10·0.6383·[-limit(1/tau_s*limit(-K_th*th_H + K_th*th_ref + db_u + db_t -
    (-K_b1*X_trgt - K_b3*Y_trgt) - K_q*q_H - K_b1*x_H - K_b2*u_H - K_b3*y_H - K_b4*v_H - 57.29578*K_b5*atan(-(dy/dz))
    - K_b6*ph_Pd - 57.29578*K_b7*atan((dx/dz)) - K_b8*th_Pd, -auth_b, auth_b) - 1/tau_s*db_s, -rate_b,
    rate_b)]/191.5)      db_s
  - d[da_s]/2/dt = -(10/10)·(10·[-limit(1/tau_s*limit(-K_ph*ph_H + K_ph*ph_ref + da_u + da_t - (-K_a1*X_trgt
    - K_a3*Y_trgt) - K_p*p_H - K_a1*x_H - K_a2*u_H - K_a3*y_H - K_a4*v_H - 57.29578*K_a5*atan(-(dy/dz))
    - K_a6*ph_Pd - 57.29578*K_a7*atan((dx/dz)) - K_a8*th_Pd, -auth_a, auth_a) - 1/tau_s*da_s, -rate_a,
    rate_a)]/20)      da_s
  - '[-(th_H)]/0.3 = -([th_H]/0.3)      negth_H'
  - '[-(ph_H)]/0.3 = -([ph_H]/0.3)      negph_H'
  - '[-(r_H)]/0.2 = -([r_H]/0.2)      negr_H'
  - '[-(dx)]/5 = -([dx]/5)      negdx'
  - '[-(dy)]/5 = -([dy]/5)      negdy'
  - '[-(dz)]/35 = -([dz]/35)      negdz'
  - '[-(dv)]/5 = -([dv]/5)      negdv'
  - '[-(dw)]/2 = -([dw]/2)      negdw'
  - '[ua]/10 = -(10·0.8000·[-u_H]/80 + 0.1000·[u_g]/1)      ua'
  - '[va]/10 = -([-v_H]/10 + 0.1000·[v_g]/1)      va'
  - '[-(va)]/10 = -([va]/10)      negva'
  - '[wa]/1 = -(10·0.5000·[-w_H]/5 + [w_g]/1)      wa'
  - '[-(ua*ua + va*va + wa*wa)]/10 = -(10·[ua*ua]/100 + 10·[va*va]/100 + 0.1000·[wa*wa]/1)      negs4'
  - '[-(-(ua*ua + va*va + wa*wa))]/10 = -([-(ua*ua + va*va + wa*wa)]/10)      s4'
  - '[dx*dx + dy*dy + dz*dz]/200 = -(0.1250·[-(dx*dx)]/25 + 0.1250·[-(dy*dy)]/25 + 10·0.6125·[-(dz*dz)]/1225)      s5'
  - '[du*dx + dv*dy + dw*dz]/25 = -([-(du*dx)]/25 + [-(dv*dy)]/25 + 10·0.2800·[-(dw*dz)]/70)      s6'
  - '[-(c_S*Ls - c_S*l_0 + d_S*Lrate)]/4.961e+06 = -(10·0.2036·[Ls]/14.14 + [-1]/1 + 0.0017·[Lrate]/1.768)      negs7'
  - '[F_S]/5e+05 = -(10·0.9922·[-max(c_S*Ls - c_S*l_0 + d_S*Lrate, 0)]/4.961e+06)      F_S'
  - '[-((dy*F_S)/Ls)]/1.768e+05 = -([(dy*F_S)/Ls]/1.768e+05)      negd_m_dy_F_S_Ls'
  - '[-((dz*F_S)/Ls)]/1.237e+06 = -([(dz*F_S)/Ls]/1.237e+06)      negd_m_dz_F_S_Ls'
  - '[aH_x]/10 = -([-(sin(th_H)*(-T_dc*(dc_trim + dc_u)/m_H))]/10 + 0.0200·[ua]/10 + 0.0006·[Va*ua]/31.62
    + 10·0.1105·[-((dx*F_S)/Ls)]/1.768e+05)      aH_x'
  - '[-(aH_x)]/10 = -([aH_x]/10)      negaH_x'
  - '[aH_y]/10 = -([(-T_dc*(dc_trim + dc_u)/m_H)*(cos(th_H)*sin(ph_H))]/10 + 0.0500·[va]/10 + 0.0018·[Va*va]/31.62
    + 10·0.1105·[-((dy*F_S)/Ls)]/1.768e+05)      aH_y'
  - '[aH_z]/20 = -([-((-T_dc*(dc_trim + dc_u)/m_H)*(cos(ph_H)*cos(th_H)))]/20 + 0.0250·[-(table(Zw, Va)*wa)]/0.5
    + 0.4905·[-1]/1 + 10·0.3867·[-((dz*F_S)/Ls)]/1.237e+06)      aH_z'
  - '[uL]/10 = -(10·0.8000·[-u_H]/80 + 0.5000·[-du]/5 + 0.1000·[u_g]/1)      uL'
  - '[-(uL)]/10 = -([uL]/10)      neguL'
  - '[vL]/5 = -(10·0.2000·[-v_H]/10 + [-(dv)]/5 + 0.2000·[v_g]/1)      vL'
  - '[wL]/2 = -(10·0.2500·[-w_H]/5 + [-(dw)]/2 + 0.5000·[w_g]/1)      wL'
  - '[-(uL*uL + vL*vL + wL*wL)]/25 = -(10·0.4000·[uL*uL]/100 + [vL*vL]/25 + 0.1600·[wL*wL]/4)      negs15'
  - '[-(-(uL*uL + vL*vL + wL*wL))]/25 = -([-(uL*uL + vL*vL + wL*wL)]/25)      s15'
  - '[-vb]/5 = -(10·0.2000·[-(sin(ps_L)*uL)]/10 + [cos(ps_L)*vL]/5)      negvb'
  - '[-ub]/5 = -(10·0.2000·[cos(ps_L)*uL]/10 + [sin(ps_L)*vL]/5)      negub'
  - '[-(ub*ub)]/25 = -([ub*ub]/25)      negm_ub_ub'
  - '[ub*ub + 0.25]/25 = -([-(ub*ub)]/25 + 0.0100·[-1]/1)      s18'
  - '[vb]/50 = -(0.1000·[-vb]/5)      s27'
  - '[dy*dy + dz*dz]/200 = -(0.1250·[-(dy*dy)]/25 + 10·0.6125·[-(dz*dz)]/1225)      s19'
  - '[57.29578*dw*dy - 57.29578*dv*dz]/2000 = -(0.2865·[-(dw*dy)]/10 + 10·0.5013·[dv*dz]/175)      s20'
  - '[dx]/10 = -(0.5000·[-(dx)]/5)      s28'
  - '[dx*dx + dz*dz]/200 = -(0.1250·[-(dx*dx)]/25 + 10·0.6125·[-(dz*dz)]/1225)      s21'
  - '[57.29578*du*dz - 57.29578*dw*dx]/2000 = -(10·0.5013·[-(du*dz)]/175 + 0.2865·[dw*dx]/10)      s22'
  - '[-(-K_th*th_H + K_th*th_ref + db_u + db_t - (-K_b1*X_trgt - K_b3*Y_trgt) - K_q*q_H - K_b1*x_H - K_b2*u_H
    - K_b3*y_H - K_b4*v_H - 57.29578*K_b5*atan(-(dy/dz)) - K_b6*ph_Pd - 57.29578*K_b7*atan((dx/dz)) -
    K_b8*th_Pd)]/19.15 = -(10·0.1045·[-(th_H)]/0.3 + 0.0522·[K_th*th_ref + db_u + db_t - (-K_b1*X_trgt
    - K_b3*Y_trgt)]/1 + [-q_H]/0.5)      negs23'
  - '[1/tau_s*limit(-K_th*th_H + K_th*th_ref + db_u + db_t - (-K_b1*X_trgt - K_b3*Y_trgt) - K_q*q_H -
    K_b1*x_H - K_b2*u_H - K_b3*y_H - K_b4*v_H - 57.29578*K_b5*atan(-(dy/dz)) - K_b6*ph_Pd - 57.29578*K_b7*atan((dx/dz))
    - K_b8*th_Pd, -auth_b, auth_b) - 1/tau_s*db_s]/191.5 = -([-limit(-K_th*th_H + K_th*th_ref + db_u +
    db_t - (-K_b1*X_trgt - K_b3*Y_trgt) - K_q*q_H - K_b1*x_H - K_b2*u_H - K_b3*y_H - K_b4*v_H - 57.29578*K_b5*atan(-(dy/dz))
    - K_b6*ph_Pd - 57.29578*K_b7*atan((dx/dz)) - K_b8*th_Pd, -auth_b, auth_b)]/19.15 + 0.1567·[db_s]/3)      s24'
  - '[-(1/tau_s*limit(-K_th*th_H + K_th*th_ref + db_u + db_t - (-K_b1*X_trgt - K_b3*Y_trgt) - K_q*q_H
    - K_b1*x_H - K_b2*u_H - K_b3*y_H - K_b4*v_H - 57.29578*K_b5*atan(-(dy/dz)) - K_b6*ph_Pd - 57.29578*K_b7*atan((dx/dz))
    - K_b8*th_Pd, -auth_b, auth_b) - 1/tau_s*db_s)]/191.5 = -([1/tau_s*limit(-K_th*th_H + K_th*th_ref
    + db_u + db_t - (-K_b1*X_trgt - K_b3*Y_trgt) - K_q*q_H - K_b1*x_H - K_b2*u_H - K_b3*y_H - K_b4*v_H
    - 57.29578*K_b5*atan(-(dy/dz)) - K_b6*ph_Pd - 57.29578*K_b7*atan((dx/dz)) - K_b8*th_Pd, -auth_b, auth_b)
    - 1/tau_s*db_s]/191.5)      negs24'
  - '[-(-K_ph*ph_H + K_ph*ph_ref + da_u + da_t - (-K_a1*X_trgt - K_a3*Y_trgt) - K_p*p_H - K_a1*x_H - K_a2*u_H
    - K_a3*y_H - K_a4*v_H - 57.29578*K_a5*atan(-(dy/dz)) - K_a6*ph_Pd - 57.29578*K_a7*atan((dx/dz)) -
    K_a8*th_Pd)]/7.35 = -(10·0.2449·[-(ph_H)]/0.3 + 0.1361·[K_ph*ph_ref + da_u + da_t - (-K_a1*X_trgt
    - K_a3*Y_trgt)]/1 + [-p_H]/0.5)      negs25'
  - '[1/tau_s*limit(-K_ph*ph_H + K_ph*ph_ref + da_u + da_t - (-K_a1*X_trgt - K_a3*Y_trgt) - K_p*p_H -
    K_a1*x_H - K_a2*u_H - K_a3*y_H - K_a4*v_H - 57.29578*K_a5*atan(-(dy/dz)) - K_a6*ph_Pd - 57.29578*K_a7*atan((dx/dz))
    - K_a8*th_Pd, -auth_a, auth_a) - 1/tau_s*da_s]/20 = -(10·0.3675·[-limit(-K_ph*ph_H + K_ph*ph_ref +
    da_u + da_t - (-K_a1*X_trgt - K_a3*Y_trgt) - K_p*p_H - K_a1*x_H - K_a2*u_H - K_a3*y_H - K_a4*v_H -
    57.29578*K_a5*atan(-(dy/dz)) - K_a6*ph_Pd - 57.29578*K_a7*atan((dx/dz)) - K_a8*th_Pd, -auth_a, auth_a)]/7.35
    + [da_s]/2)      s26'
  - '[-(1/tau_s*limit(-K_ph*ph_H + K_ph*ph_ref + da_u + da_t - (-K_a1*X_trgt - K_a3*Y_trgt) - K_p*p_H
    - K_a1*x_H - K_a2*u_H - K_a3*y_H - K_a4*v_H - 57.29578*K_a5*atan(-(dy/dz)) - K_a6*ph_Pd - 57.29578*K_a7*atan((dx/dz))
    - K_a8*th_Pd, -auth_a, auth_a) - 1/tau_s*da_s)]/20 = -([1/tau_s*limit(-K_ph*ph_H + K_ph*ph_ref + da_u
    + da_t - (-K_a1*X_trgt - K_a3*Y_trgt) - K_p*p_H - K_a1*x_H - K_a2*u_H - K_a3*y_H - K_a4*v_H - 57.29578*K_a5*atan(-(dy/dz))
    - K_a6*ph_Pd - 57.29578*K_a7*atan((dx/dz)) - K_a8*th_Pd, -auth_a, auth_a) - 1/tau_s*da_s]/20)      negs26'
  warnings:
  - 'pot ''k_r_H_fn'': poorly scaled (setting below 0.05)'
  - 'pot ''k_negdu_negm_VL_uL'': poorly scaled (setting below 0.05)'
  - 'pot ''k_dv_m_VL_vL'': poorly scaled (setting below 0.05)'
  - 'pot ''k_dw_m_VL_wL'': poorly scaled (setting below 0.05)'
  - 'pot ''g'': poorly scaled (setting below 0.05)'
  - 'pot ''k_r_L_negm_ub_ub_fCN_fatan_d_vb_sqrt_s18'': poorly scaled (setting below 0.05)'
  - 'pot ''k_r_L_negm_fCN_fatan_d_vb_sqrt_s18_vb_vb'': poorly scaled (setting below 0.05)'
  - 'pot ''d_S'': poorly scaled (setting below 0.05)'
  - 'pot ''k_aH_x_ua'': poorly scaled (setting below 0.05)'
  - 'pot ''k_aH_x_m_Va_ua'': poorly scaled (setting below 0.05)'
  - 'pot ''k_aH_y_m_Va_va'': poorly scaled (setting below 0.05)'
  - 'pot ''k_aH_z_negm_fZw_Va_wa'': poorly scaled (setting below 0.05)'
  - 'pot ''k_s18_negref'': poorly scaled (setting below 0.05)'
  notes:
  - '48 of 78 pots exactly settable with round scale factors; cannot for ''k_th_H_negq_H'' (0.166667 →
    0.1667, 2e-05 relative), ''k_ph_H_negp_H'' (0.166667 → 0.1667, 2e-05 relative), ''k_r_H_fn'' (0.00259475
    → 0.0026, 0.0018 relative), ''k_dz_negdw'' (0.571429 → 0.5714, 2.5e-06 relative), ''k_negdu_negm_VL_uL''
    (0.009261 → 0.0093, 0.00011 relative), ''k_negdu_negd_m_dx_F_S_Ls'' (0.883883 → 0.8839, 3.9e-06 relative),
    ''k_dv_m_VL_vL'' (0.0046305 → 0.0046, 0.00011 relative), ''k_dv_d_m_dy_F_S_Ls'' (0.883883 → 0.8839,
    3.9e-06 relative), ''k_dw_m_VL_wL'' (4.6305e-05 → 0.0001, 0.08 relative), ''k_dw_d_m_dz_F_S_Ls'' (0.15468
    → 0.1547, 2.5e-06 relative), ''k_r_L_negm_ub_ub_fCN_fatan_d_vb_sqrt_s18'' (0.0137812 → 0.0138, 9.1e-05
    relative), ''k_r_L_negm_fCN_fatan_d_vb_sqrt_s18_vb_vb'' (0.0137812 → 0.0138, 9.1e-05 relative), ''k_db_s_neglim_s24''
    (0.638333 → 0.6383, 5.2e-06 relative), ''c_S'' (0.203629 → 0.2036, 6.9e-06 relative), ''d_S'' (0.00170368
    → 0.0017, 0.0022 relative), ''k_F_S_negmax0_s7'' (0.992152 → 0.9922, 2e-06 relative), ''k_aH_x_m_Va_ua''
    (0.00060528 → 0.0006, 0.0078 relative), ''k_aH_x_negd_m_dx_F_S_Ls'' (0.110485 → 0.1105, 4.1e-05 relative),
    ''k_aH_y_m_Va_va'' (0.00181584 → 0.0018, 0.0023 relative), ''k_aH_y_negd_m_dy_F_S_Ls'' (0.110485 →
    0.1105, 4.1e-05 relative), ''k_aH_z_negd_m_dz_F_S_Ls'' (0.386699 → 0.3867, 2.5e-06 relative), ''k_s20_negm_dw_dy''
    (0.286479 → 0.2865, 3.8e-06 relative), ''k_s20_m_dv_dz'' (0.501338 → 0.5013, 3.8e-06 relative), ''k_s22_negm_du_dz''
    (0.501338 → 0.5013, 3.8e-06 relative), ''k_s22_m_dw_dx'' (0.286479 → 0.2865, 3.8e-06 relative), ''K_th''
    (0.104491 → 0.1045, 8.2e-06 relative), ''k_negs23_fn_2'' (0.0522193 → 0.0522, 1.3e-05 relative), ''k_s24_db_s''
    (0.156658 → 0.1567, 1.3e-05 relative), ''K_ph'' (0.244898 → 0.2449, 8.3e-06 relative), ''k_negs25_fn_3''
    (0.136054 → 0.1361, 3.3e-05 relative): the coefficients or the given maxima (x_H = 40, y_H = 40, u_H
    = 80, v_H = 10, w_H = 5, th_H = 0.3, q_H = 0.5, ph_H = 0.3, p_H = 0.5, ps_H = 0.2, r_H = 0.2, dx =
    5, dy = 5, dz = 35, du = 5, dv = 5, dw = 2, ps_L = 3.2, r_L = 2, db_s = 3, da_s = 2) are not round
    numbers'
autopatch:
  patchboard: ../../../patchboards/auto/sling_load_analog.yaml
  components: 225
  inverters: 18
  counts:
    integrator: 21
    summer: 28
    inverter: 18
    multiplier: 41
    divider: 9
    sqrt: 4
    dfg: 14
    limiter: 5
    function: 6
    reference: 1
    pot: 78
  machine:
    integrators: 100
    summers: 150
    pots: 300
    multipliers: 64
    dfgs: 24
    dacs: 64
    limiters: 40
    comparators: 32
    relays: 32
    references: 4
    functions: 24
    delays: 8
  dfgs:
  - id: negfsin_th_H
    represents: -sin(th_H)
    breakpoints: 12
    worst_error_mu: 9.5e-05
  - id: negfsin_ph_H
    represents: -sin(ph_H)
    breakpoints: 12
    worst_error_mu: 9.5e-05
  - id: negfcos_th_H
    represents: -cos(th_H)
    breakpoints: 23
    worst_error_mu: 9.5e-05
  - id: fcos_ph_H
    represents: cos(ph_H)
    breakpoints: 23
    worst_error_mu: 9.5e-05
  - id: negfZw_Va
    represents: -table(Zw, Va)
    breakpoints: 3
    worst_error_mu: 1.11022302463e-16
  - id: fMu_Va
    represents: table(Mu, Va)
    breakpoints: 3
    worst_error_mu: 2.22044604925e-16
  - id: negfMq_Va
    represents: -table(Mq, Va)
    breakpoints: 3
    worst_error_mu: 1.11022302463e-16
  - id: negfLp_Va
    represents: -table(Lp, Va)
    breakpoints: 3
    worst_error_mu: 1.11022302463e-16
  - id: fsin_ps_L
    represents: sin(ps_L)
    breakpoints: 176
    worst_error_mu: 9.5e-05
  - id: fcos_ps_L
    represents: cos(ps_L)
    breakpoints: 179
    worst_error_mu: 9.49999999998e-05
  - id: fatan_d_vb_sqrt_s18
    represents: atan((vb/sqrt(ub*ub + 0.25)))
    breakpoints: 116
    worst_error_mu: 9.5e-05
  - id: negfCN_fatan_d_vb_sqrt_s18
    represents: -table(CN, 57.29578*atan((vb/sqrt(ub*ub + 0.25))))
    breakpoints: 13
    worst_error_mu: 1.22124532709e-15
  - id: fatan_d_dy_dz
    represents: atan(-(dy/dz))
    breakpoints: 10
    worst_error_mu: 9.49999999998e-05
  - id: fatan_d_dx_dz
    represents: atan((dx/dz))
    breakpoints: 16
    worst_error_mu: 9.49999999999e-05
pot_tolerance: 0.001
pot_listing:
- id: k_x_H_negu_H
  kind: pot
  feeds: x_H
  expression: '1'
  value: 1.0
  setting: 0.2
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.2
  dialled: 0.2
  error: 0.0
  resolution: 1.0e-05
- id: k_y_H_negv_H
  kind: pot
  feeds: y_H
  expression: '1'
  value: 1.0
  setting: 0.25
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.25
  dialled: 0.25
  error: 0.0
  resolution: 1.0e-05
- id: k_negu_H_aH_x
  kind: pot
  feeds: negu_H
  expression: '1'
  value: 1.0
  setting: 0.125
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.125
  dialled: 0.125
  error: 0.0
  resolution: 1.0e-05
- id: k_negw_H_aH_z
  kind: pot
  feeds: negw_H
  expression: '1'
  value: 1.0
  setting: 0.4
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.4
  dialled: 0.4
  error: 0.0
  resolution: 1.0e-05
- id: k_th_H_negq_H
  kind: pot
  feeds: th_H
  expression: '1'
  value: 1.0
  setting: 0.166666666667
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.166666666667
  dialled: 0.16667
  error: 2.00000000001e-05
  resolution: 1.0e-05
- id: k_negq_H_m_fMu_Va_ua
  kind: pot
  feeds: negq_H
  expression: aero_H
  value: 1.0
  setting: 0.2
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.2
  dialled: 0.2
  error: 0.0
  resolution: 1.0e-05
- id: M_db
  kind: pot
  feeds: negq_H
  expression: M_db
  value: 0.06
  setting: 0.36
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.36
  dialled: 0.36
  error: 0.0
  resolution: 1.0e-05
- id: k_ph_H_negp_H
  kind: pot
  feeds: ph_H
  expression: '1'
  value: 1.0
  setting: 0.166666666667
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.166666666667
  dialled: 0.16667
  error: 2.00000000003e-05
  resolution: 1.0e-05
- id: k_negp_H_negva
  kind: pot
  feeds: negp_H
  expression: -aero_H*L_v
  value: 0.03
  setting: 0.6
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.6
  dialled: 0.6
  error: 0.0
  resolution: 1.0e-05
- id: k_negp_H_m_fLp_Va_p_H
  kind: pot
  feeds: negp_H
  expression: aero_H
  value: 1.0
  setting: 0.25
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.25
  dialled: 0.25
  error: 0.0
  resolution: 1.0e-05
- id: L_da
  kind: pot
  feeds: negp_H
  expression: L_da
  value: 0.15
  setting: 0.6
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.6
  dialled: 0.6
  error: 0.0
  resolution: 1.0e-05
- id: k_r_H_negva
  kind: pot
  feeds: r_H
  expression: aero_H*N_v
  value: 0.005
  setting: 0.25
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.25
  dialled: 0.25
  error: 0.0
  resolution: 1.0e-05
- id: k_r_H_r_H
  kind: pot
  feeds: r_H
  expression: -(aero_H*N_r - N_dp*K_r)
  value: 1.4
  setting: 0.14
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.14
  dialled: 0.14
  error: 0.0
  resolution: 1.0e-05
- id: k_r_H_fn
  kind: pot
  feeds: r_H
  expression: '2.59475488833e-05'
  value: 2.59475488833e-05
  setting: 0.00259475488833
  gain: 1.0
  flag: low
  advice: poorly scaled (setting below 0.05)
  requested: 0.00259475488833
  dialled: 0.00259
  error: 0.00183249999996
  resolution: 1.0e-05
- id: k_dz_negdw
  kind: pot
  feeds: dz
  expression: '1'
  value: 1.0
  setting: 0.571428571429
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.571428571429
  dialled: 0.57143
  error: 2.50000000024e-06
  resolution: 1.0e-05
- id: k_negdu_negm_VL_uL
  kind: pot
  feeds: negdu
  expression: aero_L*q_A*C_D/m_L
  value: 0.0009261
  setting: 0.009261
  gain: 1.0
  flag: low
  advice: poorly scaled (setting below 0.05)
  requested: 0.009261
  dialled: 0.00926
  error: 0.000107979699816
  resolution: 1.0e-05
- id: k_negdu_negd_m_dx_F_S_Ls
  kind: pot
  feeds: negdu
  expression: 1/m_L
  value: 0.00025
  setting: 0.883883476483
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.883883476483
  dialled: 0.88388
  error: 3.9331917368e-06
  resolution: 1.0e-05
- id: k_negdu_negaH_x
  kind: pot
  feeds: negdu
  expression: '1'
  value: 1.0
  setting: 0.2
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.2
  dialled: 0.2
  error: 0.0
  resolution: 1.0e-05
- id: k_dv_m_VL_vL
  kind: pot
  feeds: dv
  expression: aero_L*q_A*C_D/m_L
  value: 0.0009261
  setting: 0.0046305
  gain: 1.0
  flag: low
  advice: poorly scaled (setting below 0.05)
  requested: 0.0046305
  dialled: 0.00463
  error: 0.000107979699855
  resolution: 1.0e-05
- id: k_dv_d_m_dy_F_S_Ls
  kind: pot
  feeds: dv
  expression: 1/m_L
  value: 0.00025
  setting: 0.883883476483
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.883883476483
  dialled: 0.88388
  error: 3.93319174421e-06
  resolution: 1.0e-05
- id: k_dv_aH_y
  kind: pot
  feeds: dv
  expression: '1'
  value: 1.0
  setting: 0.2
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.2
  dialled: 0.2
  error: 0.0
  resolution: 1.0e-05
- id: k_dw_m_VL_wL
  kind: pot
  feeds: dw
  expression: aero_L*q_A*C_D/m_L
  value: 0.000926099999998
  setting: 4.63049999999e-05
  gain: 1.0
  flag: low
  advice: poorly scaled (setting below 0.05)
  requested: 4.63049999999e-05
  dialled: 5.0e-05
  error: 0.0797969981663
  resolution: 1.0e-05
- id: k_dw_d_m_dz_F_S_Ls
  kind: pot
  feeds: dw
  expression: 1/m_L
  value: 0.00025
  setting: 0.154679608385
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.154679608385
  dialled: 0.15468
  error: 2.53178451468e-06
  resolution: 1.0e-05
- id: g
  kind: pot
  feeds: dw
  expression: g
  value: 9.81
  setting: 0.04905
  gain: 1.0
  flag: low
  advice: poorly scaled (setting below 0.05)
  requested: 0.04905
  dialled: 0.04905
  error: 0.0
  resolution: 1.0e-05
- id: k_dw_aH_z
  kind: pot
  feeds: dw
  expression: '1'
  value: 1.0
  setting: 0.1
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.1
  dialled: 0.1
  error: 0.0
  resolution: 1.0e-05
- id: k_negps_L_r_L
  kind: pot
  feeds: negps_L
  expression: '1'
  value: 1.0
  setting: 0.625
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.625
  dialled: 0.625
  error: 0.0
  resolution: 1.0e-05
- id: k_r_L_negm_ub_ub_fCN_fatan_d_vb_sqrt_s18
  kind: pot
  feeds: r_L
  expression: aero_L*q_A*l_C/I_Lz
  value: 0.002205
  setting: 0.01378125
  gain: 1.0
  flag: low
  advice: poorly scaled (setting below 0.05)
  requested: 0.01378125
  dialled: 0.01378
  error: 9.07029478455e-05
  resolution: 1.0e-05
- id: k_r_L_negm_fCN_fatan_d_vb_sqrt_s18_vb_vb
  kind: pot
  feeds: r_L
  expression: aero_L*q_A*l_C/I_Lz
  value: 0.002205
  setting: 0.01378125
  gain: 1.0
  flag: low
  advice: poorly scaled (setting below 0.05)
  requested: 0.01378125
  dialled: 0.01378
  error: 9.07029478451e-05
  resolution: 1.0e-05
- id: k_db_s_neglim_s24
  kind: pot
  feeds: db_s
  expression: '1'
  value: 1.0
  setting: 0.638333333333
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.638333333333
  dialled: 0.63833
  error: 5.22193211474e-06
  resolution: 1.0e-05
- id: k_ua_negu_H
  kind: pot
  feeds: ua
  expression: '1'
  value: 1.0
  setting: 0.8
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.8
  dialled: 0.8
  error: 0.0
  resolution: 1.0e-05
- id: k_ua_negfn
  kind: pot
  feeds: ua
  expression: '1'
  value: 1.0
  setting: 0.1
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.1
  dialled: 0.1
  error: 0.0
  resolution: 1.0e-05
- id: k_va_negfn_2
  kind: pot
  feeds: va
  expression: '1'
  value: 1.0
  setting: 0.1
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.1
  dialled: 0.1
  error: 0.0
  resolution: 1.0e-05
- id: k_wa_negw_H
  kind: pot
  feeds: wa
  expression: '1'
  value: 1.0
  setting: 0.5
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.5
  dialled: 0.5
  error: 0.0
  resolution: 1.0e-05
- id: k_negs4_m_wa_wa
  kind: pot
  feeds: negs4
  expression: '1'
  value: 1.0
  setting: 0.1
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.1
  dialled: 0.1
  error: 0.0
  resolution: 1.0e-05
- id: k_s5_negm_dx_dx
  kind: pot
  feeds: s5
  expression: '1'
  value: 1.0
  setting: 0.125
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.125
  dialled: 0.125
  error: 0.0
  resolution: 1.0e-05
- id: k_s5_negm_dy_dy
  kind: pot
  feeds: s5
  expression: '1'
  value: 1.0
  setting: 0.125
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.125
  dialled: 0.125
  error: 0.0
  resolution: 1.0e-05
- id: k_s5_negm_dz_dz
  kind: pot
  feeds: s5
  expression: '1'
  value: 1.0
  setting: 0.6125
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.6125
  dialled: 0.6125
  error: 0.0
  resolution: 1.0e-05
- id: k_s6_negm_dw_dz
  kind: pot
  feeds: s6
  expression: '1'
  value: 1.0
  setting: 0.28
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.28
  dialled: 0.28
  error: 0.0
  resolution: 1.0e-05
- id: c_S
  kind: pot
  feeds: negs7
  expression: c_S
  value: 714285.714286
  setting: 0.203628586054
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.203628586054
  dialled: 0.20363
  error: 6.94375114095e-06
  resolution: 1.0e-05
- id: d_S
  kind: pot
  feeds: negs7
  expression: d_S
  value: 4780.91443926
  setting: 0.00170367898279
  gain: 1.0
  flag: low
  advice: poorly scaled (setting below 0.05)
  requested: 0.00170367898279
  dialled: 0.0017
  error: 0.002159434278
  resolution: 1.0e-05
- id: k_F_S_negmax0_s7
  kind: pot
  feeds: F_S
  expression: '1'
  value: 1.0
  setting: 0.992152
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.992152
  dialled: 0.99215
  error: 2.01582015665e-06
  resolution: 1.0e-05
- id: k_aH_x_ua
  kind: pot
  feeds: aH_x
  expression: -aero_H*m_H*X_u/m_H
  value: 0.02
  setting: 0.02
  gain: 1.0
  flag: low
  advice: poorly scaled (setting below 0.05)
  requested: 0.02
  dialled: 0.02
  error: 0.0
  resolution: 1.0e-05
- id: k_aH_x_m_Va_ua
  kind: pot
  feeds: aH_x
  expression: aero_H*0.5*rho*f_e/m_H
  value: 0.00019140625
  setting: 0.000605279708392
  gain: 1.0
  flag: low
  advice: poorly scaled (setting below 0.05)
  requested: 0.000605279708392
  dialled: 0.00061
  error: 0.00779852941207
  resolution: 1.0e-05
- id: k_aH_x_negd_m_dx_F_S_Ls
  kind: pot
  feeds: aH_x
  expression: 1/m_H
  value: 6.25e-05
  setting: 0.11048543456
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.11048543456
  dialled: 0.11049
  error: 4.13216422603e-05
  resolution: 1.0e-05
- id: k_aH_y_va
  kind: pot
  feeds: aH_y
  expression: -aero_H*m_H*Y_v/m_H
  value: 0.05
  setting: 0.05
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.05
  dialled: 0.05
  error: 0.0
  resolution: 1.0e-05
- id: k_aH_y_m_Va_va
  kind: pot
  feeds: aH_y
  expression: aero_H*0.5*rho*f_y/m_H
  value: 0.00057421875
  setting: 0.00181583912517
  gain: 1.0
  flag: low
  advice: poorly scaled (setting below 0.05)
  requested: 0.00181583912517
  dialled: 0.00182
  error: 0.00229143362293
  resolution: 1.0e-05
- id: k_aH_y_negd_m_dy_F_S_Ls
  kind: pot
  feeds: aH_y
  expression: 1/m_H
  value: 6.25e-05
  setting: 0.11048543456
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.11048543456
  dialled: 0.11049
  error: 4.13216422617e-05
  resolution: 1.0e-05
- id: k_aH_z_negm_fZw_Va_wa
  kind: pot
  feeds: aH_z
  expression: aero_H*m_H/m_H
  value: 1.0
  setting: 0.025
  gain: 1.0
  flag: low
  advice: poorly scaled (setting below 0.05)
  requested: 0.025
  dialled: 0.025
  error: 0.0
  resolution: 1.0e-05
- id: k_aH_z_negref
  kind: pot
  feeds: aH_z
  expression: m_H*g/m_H
  value: 9.81
  setting: 0.4905
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.4905
  dialled: 0.4905
  error: 0.0
  resolution: 1.0e-05
- id: k_aH_z_negd_m_dz_F_S_Ls
  kind: pot
  feeds: aH_z
  expression: 1/m_H
  value: 6.25e-05
  setting: 0.386699020961
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.386699020961
  dialled: 0.3867
  error: 2.53178454978e-06
  resolution: 1.0e-05
- id: k_uL_negu_H
  kind: pot
  feeds: uL
  expression: '1'
  value: 1.0
  setting: 0.8
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.8
  dialled: 0.8
  error: 0.0
  resolution: 1.0e-05
- id: k_uL_negdu
  kind: pot
  feeds: uL
  expression: '1'
  value: 1.0
  setting: 0.5
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.5
  dialled: 0.5
  error: 0.0
  resolution: 1.0e-05
- id: k_uL_negfn
  kind: pot
  feeds: uL
  expression: '1'
  value: 1.0
  setting: 0.1
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.1
  dialled: 0.1
  error: 0.0
  resolution: 1.0e-05
- id: k_vL_negv_H
  kind: pot
  feeds: vL
  expression: '1'
  value: 1.0
  setting: 0.2
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.2
  dialled: 0.2
  error: 0.0
  resolution: 1.0e-05
- id: k_vL_negfn_2
  kind: pot
  feeds: vL
  expression: '1'
  value: 1.0
  setting: 0.2
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.2
  dialled: 0.2
  error: 0.0
  resolution: 1.0e-05
- id: k_wL_negw_H
  kind: pot
  feeds: wL
  expression: '1'
  value: 1.0
  setting: 0.25
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.25
  dialled: 0.25
  error: 0.0
  resolution: 1.0e-05
- id: k_wL_negfn_3
  kind: pot
  feeds: wL
  expression: '1'
  value: 1.0
  setting: 0.5
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.5
  dialled: 0.5
  error: 0.0
  resolution: 1.0e-05
- id: k_negs15_m_uL_uL
  kind: pot
  feeds: negs15
  expression: '1'
  value: 1.0
  setting: 0.4
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.4
  dialled: 0.4
  error: 0.0
  resolution: 1.0e-05
- id: k_negs15_m_wL_wL
  kind: pot
  feeds: negs15
  expression: '1'
  value: 1.0
  setting: 0.16
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.16
  dialled: 0.16
  error: 0.0
  resolution: 1.0e-05
- id: k_negvb_negm_fsin_ps_L_uL
  kind: pot
  feeds: negvb
  expression: '1'
  value: 1.0
  setting: 0.2
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.2
  dialled: 0.2
  error: 0.0
  resolution: 1.0e-05
- id: k_negub_m_fcos_ps_L_uL
  kind: pot
  feeds: negub
  expression: '1'
  value: 1.0
  setting: 0.2
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.2
  dialled: 0.2
  error: 0.0
  resolution: 1.0e-05
- id: k_s18_negref
  kind: pot
  feeds: s18
  expression: '0.25'
  value: 0.25
  setting: 0.01
  gain: 1.0
  flag: low
  advice: poorly scaled (setting below 0.05)
  requested: 0.01
  dialled: 0.01
  error: 0.0
  resolution: 1.0e-05
- id: k_s27_negvb
  kind: pot
  feeds: s27
  expression: '1'
  value: 1.0
  setting: 0.1
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.1
  dialled: 0.1
  error: 0.0
  resolution: 1.0e-05
- id: k_s19_negm_dy_dy
  kind: pot
  feeds: s19
  expression: '1'
  value: 1.0
  setting: 0.125
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.125
  dialled: 0.125
  error: 0.0
  resolution: 1.0e-05
- id: k_s19_negm_dz_dz
  kind: pot
  feeds: s19
  expression: '1'
  value: 1.0
  setting: 0.6125
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.6125
  dialled: 0.6125
  error: 0.0
  resolution: 1.0e-05
- id: k_s20_negm_dw_dy
  kind: pot
  feeds: s20
  expression: '57.29578'
  value: 57.29578
  setting: 0.2864789
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.2864789
  dialled: 0.28648
  error: 3.83972432206e-06
  resolution: 1.0e-05
- id: k_s20_m_dv_dz
  kind: pot
  feeds: s20
  expression: '57.29578'
  value: 57.29578
  setting: 0.501338075
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.501338075
  dialled: 0.50134
  error: 3.83972432123e-06
  resolution: 1.0e-05
- id: k_s28_negdx
  kind: pot
  feeds: s28
  expression: '1'
  value: 1.0
  setting: 0.5
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.5
  dialled: 0.5
  error: 0.0
  resolution: 1.0e-05
- id: k_s21_negm_dx_dx
  kind: pot
  feeds: s21
  expression: '1'
  value: 1.0
  setting: 0.125
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.125
  dialled: 0.125
  error: 0.0
  resolution: 1.0e-05
- id: k_s21_negm_dz_dz
  kind: pot
  feeds: s21
  expression: '1'
  value: 1.0
  setting: 0.6125
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.6125
  dialled: 0.6125
  error: 0.0
  resolution: 1.0e-05
- id: k_s22_negm_du_dz
  kind: pot
  feeds: s22
  expression: '57.29578'
  value: 57.29578
  setting: 0.501338075
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.501338075
  dialled: 0.50134
  error: 3.83972432167e-06
  resolution: 1.0e-05
- id: k_s22_m_dw_dx
  kind: pot
  feeds: s22
  expression: '57.29578'
  value: 57.29578
  setting: 0.2864789
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.2864789
  dialled: 0.28648
  error: 3.83972432206e-06
  resolution: 1.0e-05
- id: K_th
  kind: pot
  feeds: negs23
  expression: K_th
  value: 66.7
  setting: 0.104490861619
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.104490861619
  dialled: 0.10449
  error: 8.24587706059e-06
  resolution: 1.0e-05
- id: k_negs23_fn_2
  kind: pot
  feeds: negs23
  expression: '1'
  value: 1.0
  setting: 0.0522193211488
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.0522193211488
  dialled: 0.05222
  error: 1.3e-05
  resolution: 1.0e-05
- id: k_s24_db_s
  kind: pot
  feeds: s24
  expression: 1/tau_s
  value: 10.0
  setting: 0.156657963446
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.156657963446
  dialled: 0.15666
  error: 1.30000000005e-05
  resolution: 1.0e-05
- id: K_ph
  kind: pot
  feeds: negs25
  expression: K_ph
  value: 60.0
  setting: 0.244897959184
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.244897959184
  dialled: 0.2449
  error: 8.33333333327e-06
  resolution: 1.0e-05
- id: k_negs25_fn_3
  kind: pot
  feeds: negs25
  expression: '1'
  value: 1.0
  setting: 0.136054421769
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.136054421769
  dialled: 0.13605
  error: 3.25000000001e-05
  resolution: 1.0e-05
- id: k_s26_neglim_s25
  kind: pot
  feeds: s26
  expression: 1/tau_s
  value: 10.0
  setting: 0.3675
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.3675
  dialled: 0.3675
  error: 0.0
  resolution: 1.0e-05
static_check:
  tolerance: 0.001
  ics:
    x_H: 0.025
    y_H: -0.025
    negu_H: -0.025
    negv_H: 0.15
    negw_H: -0.06
    th_H: 0.1
    negq_H: -0.04
    ph_H: -0.0666666666667
    negp_H: -0.06
    ps_H: 0.1
    r_H: 0.05
    dx: 0.16
    dy: -0.12
    dz: 0.2
    negdu: -0.06
    dv: 0.05
    dw: 0.025
    negps_L: -0.09375
    r_L: 0.05
    db_s: 0.166666666667
    da_s: -0.2
  states:
    x_H: 1.0
    y_H: -1.0
    u_H: 2.0
    v_H: -1.5
    w_H: 0.3
    th_H: 0.03
    q_H: 0.02
    ph_H: -0.02
    p_H: 0.03
    ps_H: 0.02
    r_H: 0.01
    dx: 0.8
    dy: -0.6
    dz: 7.0
    du: 0.3
    dv: 0.25
    dw: 0.05
    ps_L: 0.3
    r_L: 0.1
    db_s: 0.5
    da_s: -0.4
  dacs: {}
  expected:
    x_H:
      output: 0.025
      derivative: 0.05
    y_H:
      output: -0.025
      derivative: -0.0375
    negu_H:
      output: -0.025
      derivative: -0.00287169049712
    negv_H:
      output: 0.15
      derivative: 0.0646843753344
    negw_H:
      output: -0.06
      derivative: -0.609368911066
    th_H:
      output: 0.1
      derivative: 0.0666666666667
    negq_H:
      output: -0.04
      derivative: -0.0774820643376
    ph_H:
      output: -0.0666666666667
      derivative: 0.1
    negp_H:
      output: -0.06
      derivative: 0.151510761397
    ps_H:
      output: 0.1
      derivative: 0.05
    r_H:
      output: 0.05
      derivative: -0.205909090909
    dx:
      output: 0.16
      derivative: 0.06
    dy:
      output: -0.12
      derivative: 0.05
    dz:
      output: 0.2
      derivative: 0.00142857142857
    negdu:
      output: -0.06
      derivative: 0.557887305996
    dv:
      output: 0.05
      derivative: 0.513091588359
    dw:
      output: 0.025
      derivative: -7.79293207093
    negps_L:
      output: -0.09375
      derivative: -0.03125
    r_L:
      output: 0.05
      derivative: -0.00535477008112
    db_s:
      output: 0.166666666667
      derivative: -1.66666666667
    da_s:
      output: -0.2
      derivative: 2.5
    negth_H:
      output: -0.1
    negph_H:
      output: 0.0666666666667
    negr_H:
      output: -0.05
    negdx:
      output: -0.16
    negdy:
      output: 0.12
    negdz:
      output: -0.2
    negdv:
      output: -0.05
    negdw:
      output: -0.025
    negm_dx_dx:
      output: -0.0256
    negm_dy_dy:
      output: -0.0144
    negm_dz_dz:
      output: -0.04
    negm_du_dx:
      output: -0.0096
    negm_dv_dy:
      output: 0.006
    negm_dw_dz:
      output: -0.005
    negm_dw_dy:
      output: 0.003
    m_dv_dz:
      output: 0.01
    negm_du_dz:
      output: -0.012
    m_dw_dx:
      output: 0.004
    d_dy_dz:
      output: -0.6
    negfsin_th_H:
      output: -0.059991000405
    negfsin_ph_H:
      output: 0.0399973333867
    negfcos_th_H:
      output: -0.999550033749
    m_fcos_th_H_fsin_ph_H:
      output: -0.0399793359365
    fcos_ph_H:
      output: 0.999800006667
    negm_fcos_ph_H_fcos_th_H:
      output: -0.999350130406
    fsin_ps_L:
      output: 0.295520206661
    fcos_ps_L:
      output: 0.955336489126
    fatan_d_dy_dz:
      output: 0.427526468391
    negfn:
      output: 0.0
    negfn_2:
      output: 0.0
    negfn_3:
      output: 0.0
    fn:
      output: -0.613125
    negm_fsin_th_H_fn:
      output: 0.0367819821233
    m_fn_fcos_th_H_fsin_ph_H:
      output: 0.0245123303461
    negm_fn_fcos_ph_H_fcos_th_H:
      output: 0.612726548705
    fn_2:
      output: 0.0
    fn_3:
      output: 0.0
    negref:
      output: -1.0
    ua:
      output: 0.2
    m_ua_ua:
      output: 0.04
    va:
      output: -0.15
    negva:
      output: 0.15
    m_va_va:
      output: 0.0225
    wa:
      output: 0.3
    m_wa_wa:
      output: 0.09
    negs4:
      output: -0.634
    s4:
      output: 0.634
    Va:
      output: 0.796241169496
    m_Va_ua:
      output: 0.159248233899
    m_Va_va:
      output: -0.119436175424
    negfZw_Va:
      output: 0.637769034936
    negm_fZw_Va_wa:
      output: 0.191330710481
    fMu_Va:
      output: 0.949641286752
    m_fMu_Va_ua:
      output: 0.18992825735
    negfMq_Va:
      output: 0.512589678312
    m_fMq_Va_q_H:
      output: -0.0205035871325
    negfLp_Va:
      output: 0.81007174265
    m_fLp_Va_p_H:
      output: -0.048604304559
    s5:
      output: 0.25
    Ls:
      output: 0.5
    s6:
      output: 0.0176
    Lrate:
      output: 0.0352
    negs7:
      output: -0.0182028997691
    negmax0_s7:
      output: -0.0182028997691
    F_S:
      output: 0.180600434117
    negm_dx_F_S:
      output: -0.0288960694588
    m_dy_F_S:
      output: -0.0216720520941
    m_dz_F_S:
      output: 0.0361200868235
    negd_m_dx_F_S_Ls:
      output: -0.0577921389176
    d_m_dy_F_S_Ls:
      output: -0.0433441041882
    negd_m_dy_F_S_Ls:
      output: 0.0433441041882
    d_m_dz_F_S_Ls:
      output: 0.072240173647
    negd_m_dz_F_S_Ls:
      output: -0.072240173647
    aH_x:
      output: 0.022973523977
    negaH_x:
      output: -0.022973523977
    aH_y:
      output: -0.0646843753344
    aH_z:
      output: 0.152342227767
    uL:
      output: 0.23
    neguL:
      output: -0.23
    m_uL_uL:
      output: 0.0529
    negm_fsin_ps_L_uL:
      output: -0.0679696475321
    m_fcos_ps_L_uL:
      output: 0.219727392499
    vL:
      output: -0.25
    m_vL_vL:
      output: 0.0625
    m_fcos_ps_L_vL:
      output: -0.238834122281
    m_fsin_ps_L_vL:
      output: -0.0738800516653
    wL:
      output: 0.175
    m_wL_wL:
      output: 0.030625
    negs15:
      output: -0.279
    s15:
      output: 0.279
    VL:
      output: 0.52820450585
    negm_VL_uL:
      output: -0.121487036345
    m_VL_vL:
      output: -0.132051126462
    m_VL_wL:
      output: 0.0924357885237
    negvb:
      output: 0.374773417346
    negub:
      output: -0.365574733332
    m_ub_ub:
      output: 0.133644885651
    negm_ub_ub:
      output: -0.133644885651
    s18:
      output: 0.143644885651
    sqrt_s18:
      output: 0.379005126154
    s27:
      output: -0.0374773417346
    d_vb_sqrt_s18:
      output: -0.0988834692418
    fatan_d_vb_sqrt_s18:
      output: -0.389892113797
    negfCN_fatan_d_vb_sqrt_s18:
      output: 0.93918109202
    negm_ub_ub_fCN_fatan_d_vb_sqrt_s18:
      output: 0.125516749649
    m_fCN_fatan_d_vb_sqrt_s18_vb:
      output: 0.351980107363
    negm_fCN_fatan_d_vb_sqrt_s18_vb_vb:
      output: 0.131912787674
    s19:
      output: 0.2468
    s20:
      output: -0.0509932442
    ph_Pd:
      output: -0.206617683144
    s28:
      output: 0.08
    d_dx_dz:
      output: 0.4
    fatan_d_dx_dz:
      output: 0.227584014287
    s21:
      output: 0.2482
    s22:
      output: 0.0590146534
    th_Pd:
      output: 0.237770561644
    negs23:
      output: 0.144490861619
    neglim_s23:
      output: 0.144490861619
    s24:
      output: -0.170600522193
    negs24:
      output: 0.170600522193
    neglim_s24:
      output: 0.0261096605744
    negs25:
      output: -0.103265306122
    neglim_s25:
      output: -0.103265306122
    s26:
      output: 0.5795
    negs26:
      output: -0.5795
    neglim_s26:
      output: -0.25
    k_x_H_negu_H:
      output: -0.005
    k_y_H_negv_H:
      output: 0.0375
    k_negu_H_aH_x:
      output: 0.00287169049712
    k_negw_H_aH_z:
      output: 0.0609368911066
    k_th_H_negq_H:
      output: -0.00666666666667
    k_negq_H_m_fMu_Va_ua:
      output: 0.0379856514701
    M_db:
      output: 0.06
    k_ph_H_negp_H:
      output: -0.01
    k_negp_H_negva:
      output: 0.09
    k_negp_H_m_fLp_Va_p_H:
      output: -0.0121510761397
    L_da:
      output: -0.12
    k_r_H_negva:
      output: 0.0375
    k_r_H_r_H:
      output: 0.007
    k_r_H_fn:
      output: -0.00159090909091
    k_dz_negdw:
      output: -0.0142857142857
    k_negdu_negm_VL_uL:
      output: -0.0011250914436
    k_negdu_negd_m_dx_F_S_Ls:
      output: -0.0510815166599
    k_negdu_negaH_x:
      output: -0.00459470479539
    k_dv_m_VL_vL:
      output: -0.000611462741084
    k_dv_d_m_dy_F_S_Ls:
      output: -0.0383111374949
    k_dv_aH_y:
      output: -0.0129368750669
    k_dw_m_VL_wL:
      output: 4.28023918758e-06
    k_dw_d_m_dz_F_S_Ls:
      output: 0.0111740817693
    g:
      output: -0.04905
    k_dw_aH_z:
      output: 0.0152342227767
    k_negps_L_r_L:
      output: 0.03125
    k_r_L_negm_ub_ub_fCN_fatan_d_vb_sqrt_s18:
      output: 0.0017297777061
    k_r_L_negm_fCN_fatan_d_vb_sqrt_s18_vb_vb:
      output: 0.00181792310513
    k_db_s_neglim_s24:
      output: 0.0166666666667
    k_ua_negu_H:
      output: -0.02
    k_ua_negfn:
      output: 0.0
    k_va_negfn_2:
      output: 0.0
    k_wa_negw_H:
      output: -0.03
    k_negs4_m_wa_wa:
      output: 0.009
    k_s5_negm_dx_dx:
      output: -0.0032
    k_s5_negm_dy_dy:
      output: -0.0018
    k_s5_negm_dz_dz:
      output: -0.0245
    k_s6_negm_dw_dz:
      output: -0.0014
    c_S:
      output: 0.101814293027
    d_S:
      output: 5.99695001944e-05
    k_F_S_negmax0_s7:
      output: -0.0180600434117
    k_aH_x_ua:
      output: 0.004
    k_aH_x_m_Va_ua:
      output: 9.63897245764e-05
    k_aH_x_negd_m_dx_F_S_Ls:
      output: -0.00638518958248
    k_aH_y_va:
      output: -0.0075
    k_aH_y_m_Va_va:
      output: -0.000216876880297
    k_aH_y_negd_m_dy_F_S_Ls:
      output: 0.00478889218686
    k_aH_z_negm_fZw_Va_wa:
      output: 0.00478326776202
    k_aH_z_negref:
      output: -0.4905
    k_aH_z_negd_m_dz_F_S_Ls:
      output: -0.0279352044234
    k_uL_negu_H:
      output: -0.02
    k_uL_negdu:
      output: -0.03
    k_uL_negfn:
      output: 0.0
    k_vL_negv_H:
      output: 0.03
    k_vL_negfn_2:
      output: 0.0
    k_wL_negw_H:
      output: -0.015
    k_wL_negfn_3:
      output: 0.0
    k_negs15_m_uL_uL:
      output: 0.02116
    k_negs15_m_wL_wL:
      output: 0.0049
    k_negvb_negm_fsin_ps_L_uL:
      output: -0.0135939295064
    k_negub_m_fcos_ps_L_uL:
      output: 0.0439454784998
    k_s18_negref:
      output: -0.01
    k_s27_negvb:
      output: 0.0374773417346
    k_s19_negm_dy_dy:
      output: -0.0018
    k_s19_negm_dz_dz:
      output: -0.0245
    k_s20_negm_dw_dy:
      output: 0.0008594367
    k_s20_m_dv_dz:
      output: 0.00501338075
    k_s28_negdx:
      output: -0.08
    k_s21_negm_dx_dx:
      output: -0.0032
    k_s21_negm_dz_dz:
      output: -0.0245
    k_s22_negm_du_dz:
      output: -0.0060160569
    k_s22_m_dw_dx:
      output: 0.0011459156
    K_th:
      output: -0.0104490861619
    k_negs23_fn_2:
      output: 0.0
    k_s24_db_s:
      output: 0.0261096605744
    K_ph:
      output: 0.0163265306122
    k_negs25_fn_3:
      output: 0.0
    k_s26_neglim_s25:
      output: -0.03795
dynamic_check:
  length: 5.0
  tolerance: 0.5
  variables:
  - x_H
  - y_H
  - negu_H
  - negv_H
  - negw_H
  - th_H
  - negq_H
  - ph_H
  - negp_H
  - ps_H
  - r_H
  - dx
  - dy
  - dz
  - negdu
  - dv
  - dw
  - negps_L
  - r_L
  - db_s
  - da_s
  reference: sling_load_analog_check.csv
  coefficients: continuous
  digital_simulation:
    method: DOP853
    rtol: 1.0e-10
    atol: 1.0e-12
