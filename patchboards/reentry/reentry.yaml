patchboard: reentry, three axes (annotated for the scaling program)
description: |
  Seed 000 §4.1/§4.2/§6.2: the small-perturbation equations of the booster with the
  preprocessor's coefficients K1..K21 on multiplying DACs (stairsteps every 1 s), the
  synthesised aero gain schedules on DACs, first-order surface actuators with position
  limits (on the command) and rate limits (on the rate), APS jets as three-level relays
  with dead band and hysteresis on straight switching lines, gated off at 240 s by a
  DAC, and a 0.14 s transport delay for the valves.  Written by hand in the annotation
  format the scaling program reads (patchboards/scaled/*.yaml); pot settings here are
  placeholders: the tape build computes them.  The study's main tape is auto-patched from
  the same problem (patchboards/reentry/reentry_auto.yaml); this hand patch is its
  comparison ('hybridsim tape build runtapes/reentry/reentry.yaml --patch
  patchboards/reentry/reentry.yaml -o runtapes/reentry/built/reentry_hand.yaml').  It was
  written before the problem's pitch blending logic and realises the problem at blend = 0
  (the §6.2 strategy) only.
components:
  # ---- pitch: alpha, q, elevon, pitch jets
  - {id: a, type: integrator, inputs: [dK1, kq_a, dK2], represents: "a"}
  - {id: dK1, type: dac, input: a, realises: "K1"}
  - {id: kq_a, type: pot, setting: 0.5, input: nq}
  - {id: dK2, type: dac, input: de, realises: "K2"}
  - {id: q, type: integrator, inputs: [dK3, dK4, {from: dK5, gain: 10}, kjy], represents: "q"}
  - {id: dK3, type: dac, input: a, realises: "K3"}
  - {id: dK4, type: dac, input: q, realises: "K4"}
  - {id: dK5, type: dac, input: de, realises: "K5"}
  - {id: kjy, type: pot, setting: 0.5, input: njyd, realises: "K6"}
  - {id: nq, type: inverter, inputs: [q]}
  - {id: nac, type: dac, represents: "-alpha_c", scale: 3.0}
  - {id: ea, type: summer, inputs: [a, nac], represents: "alpha_c - a", scale: 3.0}
  # elevon law (Eq. 4.2-4) with scheduled gains, position limit, actuator with rate limit
  - {id: decn, type: summer, inputs: [dKa, {from: dKq, gain: 10}], represents: "K_q*q - K_alpha*(alpha_c - a)", scale: 100.0}
  - {id: dKa, type: dac, input: ea, realises: "K_alpha"}
  - {id: dKq, type: dac, input: q, realises: "K_q"}
  - {id: decl, type: limiter, input: decn, low: -0.2, high: 0.2}
  - {id: sde, type: summer, inputs: [{from: kde1, gain: 10}, {from: kde2, gain: 10}], represents: "(-limit(K_q*q - K_alpha*(alpha_c - a), -dmax_e, dmax_e) - de)/tau_e", scale: 200.0}
  - {id: kde1, type: pot, setting: 0.5, input: decl}
  - {id: kde2, type: pot, setting: 0.5, input: de}
  - {id: lde, type: limiter, input: sde, low: -0.1, high: 0.1}
  - {id: nlde, type: inverter, inputs: [lde]}
  - {id: de, type: integrator, inputs: [{from: kde, gain: 10}], represents: "de"}
  - {id: kde, type: pot, setting: 0.5, input: nlde}
  # pitch jets: switching line E_y = kpy (a - alpha_c) + kry q (Eq. 4.2-2), APS on until 240 s, relay, 0.14 s valve delay
  - {id: ey, type: summer, inputs: [kpy, kry], represents: "kpy*(a - alpha_c) + kry*q", scale: 10.0}
  - {id: kpy, type: pot, setting: 0.5, input: ea, realises: "kpy"}
  - {id: kry, type: pot, setting: 0.5, input: nq, realises: "kry"}
  - {id: eyg, type: summer, inputs: [daps_y], represents: "-aps_on*(kpy*(a - alpha_c) + kry*q)", scale: 10.0}
  - {id: daps_y, type: dac, input: ey, realises: "aps_on"}
  - {id: jy, type: relay, input: eyg, deadband: 0.03, hysteresis: 0.006, magnitude: 0.5, scale: 2.0, represents: "relay(-aps_on*(kpy*(a - alpha_c) + kry*q), dbj, hj, 1)"}
  - {id: jyd, type: delay, input: jy, time: 0.14, scale: 2.0, represents: "delay(relay(-aps_on*(kpy*(a - alpha_c) + kry*q), dbj, hj, 1), 0.14)"}
  - {id: njyd, type: inverter, inputs: [jyd]}
  # ---- lateral: beta, p, r, phi, psi
  - {id: b, type: integrator, inputs: [dK7, {from: dK8, gain: 10}, dK9, dK10, dK11], represents: "b"}
  - {id: dK7, type: dac, input: b, realises: "K7"}
  - {id: dK8, type: dac, input: p, realises: "K8"}
  - {id: dK9, type: dac, input: r, realises: "K9"}
  - {id: dK10, type: dac, input: phi, realises: "K10"}
  - {id: dK11, type: dac, input: dr, realises: "K11"}
  - {id: p, type: integrator, inputs: [{from: dK12, gain: 10}, dK13, dK14, {from: dK15, gain: 10}, {from: dK16, gain: 10}, kjxp, kjzp], represents: "p"}
  - {id: dK12, type: dac, input: b, realises: "K12"}
  - {id: dK13, type: dac, input: p, realises: "K13"}
  - {id: dK14, type: dac, input: r, realises: "K14"}
  - {id: dK15, type: dac, input: da, realises: "K15"}
  - {id: dK16, type: dac, input: dr, realises: "K16"}
  - {id: kjxp, type: pot, setting: 0.5, input: njxd, realises: "K22"}
  - {id: kjzp, type: pot, setting: 0.5, input: njzd, realises: "K24"}
  - {id: r, type: integrator, inputs: [dK17, dK18, dK19, dK20, {from: dK21, gain: 10}, kjxr, kjzr], represents: "r"}
  - {id: dK17, type: dac, input: b, realises: "K17"}
  - {id: dK18, type: dac, input: p, realises: "K18"}
  - {id: dK19, type: dac, input: r, realises: "K19"}
  - {id: dK20, type: dac, input: da, realises: "K20"}
  - {id: dK21, type: dac, input: dr, realises: "K21"}
  - {id: kjxr, type: pot, setting: 0.5, input: njxd, realises: "K23"}
  - {id: kjzr, type: pot, setting: 0.5, input: njzd, realises: "K25"}
  - {id: phi, type: integrator, inputs: [kphi], represents: "phi"}
  - {id: kphi, type: pot, setting: 0.5, input: np}
  - {id: psi, type: integrator, inputs: [kpsi], represents: "psi"}
  - {id: kpsi, type: pot, setting: 0.5, input: nr}
  - {id: np, type: inverter, inputs: [p]}
  - {id: nr, type: inverter, inputs: [r]}
  - {id: npsi, type: inverter, inputs: [psi]}
  - {id: nphic, type: dac, represents: "-phi_c", scale: 5.0}
  - {id: ephi, type: summer, inputs: [phi, nphic], represents: "phi_c - phi", scale: 5.0}
  # aileron law (Eq. 4.2-5) and rudder yaw damper (Eq. 4.2-6), gains scheduled and on from 220 s
  - {id: dan, type: summer, inputs: [dKba, dKpa, dKpha], represents: "KBA*b + KPA*p - KPHA*(phi_c - phi)", scale: 100.0}
  - {id: dKba, type: dac, input: b, realises: "KBA"}
  - {id: dKpa, type: dac, input: p, realises: "KPA"}
  - {id: dKpha, type: dac, input: ephi, realises: "KPHA"}
  - {id: danl, type: limiter, input: dan, low: -0.15, high: 0.15}
  - {id: sda, type: summer, inputs: [{from: kda1, gain: 10}, {from: kda2, gain: 10}], represents: "(-limit(KBA*b + KPA*p - KPHA*(phi_c - phi), -dmax_a, dmax_a) - da)/tau_a", scale: 200.0}
  - {id: kda1, type: pot, setting: 0.5, input: danl}
  - {id: kda2, type: pot, setting: 0.5, input: da}
  - {id: lda, type: limiter, input: sda, low: -0.1, high: 0.1}
  - {id: nlda, type: inverter, inputs: [lda]}
  - {id: da, type: integrator, inputs: [{from: kda, gain: 10}], represents: "da"}
  - {id: kda, type: pot, setting: 0.5, input: nlda}
  - {id: drn, type: summer, inputs: [dKrr], represents: "KRR*r", scale: 100.0}
  - {id: dKrr, type: dac, input: r, realises: "KRR"}
  - {id: drnl, type: limiter, input: drn, low: -0.15, high: 0.15}
  - {id: sdr, type: summer, inputs: [{from: kdr1, gain: 10}, {from: kdr2, gain: 10}], represents: "(-limit(KRR*r, -dmax_r, dmax_r) - dr)/tau_r", scale: 200.0}
  - {id: kdr1, type: pot, setting: 0.5, input: drnl}
  - {id: kdr2, type: pot, setting: 0.5, input: dr}
  - {id: ldr, type: limiter, input: sdr, low: -0.1, high: 0.1}
  - {id: nldr, type: inverter, inputs: [ldr]}
  - {id: dr, type: integrator, inputs: [{from: kdr, gain: 10}], represents: "dr"}
  - {id: kdr, type: pot, setting: 0.5, input: nldr}
  # roll and yaw jets: E_x = kpx (phi - phi_c) + krx p, E_z = kpz psi + krz r (Eqs. 4.2-1, 4.2-3)
  - {id: ex, type: summer, inputs: [kpx, {from: krx, gain: 10}], represents: "kpx*(phi - phi_c) + krx*p", scale: 10.0}
  - {id: kpx, type: pot, setting: 0.5, input: ephi, realises: "kpx"}
  - {id: krx, type: pot, setting: 0.5, input: np, realises: "krx"}
  - {id: exg, type: summer, inputs: [daps_x], represents: "-aps_on*(kpx*(phi - phi_c) + krx*p)", scale: 10.0}
  - {id: daps_x, type: dac, input: ex, realises: "aps_on"}
  - {id: jx, type: relay, input: exg, deadband: 0.03, hysteresis: 0.006, magnitude: 0.5, scale: 2.0, represents: "relay(-aps_on*(kpx*(phi - phi_c) + krx*p), dbj, hj, 1)"}
  - {id: jxd, type: delay, input: jx, time: 0.14, scale: 2.0, represents: "delay(relay(-aps_on*(kpx*(phi - phi_c) + krx*p), dbj, hj, 1), 0.14)"}
  - {id: njxd, type: inverter, inputs: [jxd]}
  - {id: ez, type: summer, inputs: [kpz, krz], represents: "kpz*psi + krz*r", scale: 10.0}
  - {id: kpz, type: pot, setting: 0.5, input: npsi, realises: "kpz"}
  - {id: krz, type: pot, setting: 0.5, input: nr, realises: "krz"}
  - {id: ezg, type: summer, inputs: [daps_z], represents: "-aps_on*(kpz*psi + krz*r)", scale: 10.0}
  - {id: daps_z, type: dac, input: ez, realises: "aps_on"}
  - {id: jz, type: relay, input: ezg, deadband: 0.03, hysteresis: 0.006, magnitude: 0.5, scale: 2.0, represents: "relay(-aps_on*(kpz*psi + krz*r), dbj, hj, 1)"}
  - {id: jzd, type: delay, input: jz, time: 0.14, scale: 2.0, represents: "delay(relay(-aps_on*(kpz*psi + krz*r), dbj, hj, 1), 0.14)"}
  - {id: njzd, type: inverter, inputs: [jzd]}
  # ---- APS propellant: W = integral of (F/Isp)|jet| dt, one integrator per axis, |jet| = jet*jet (jet 0 or +-1)
  - {id: fy, type: multiplier, x: jyd, y: njyd}
  - {id: fx, type: multiplier, x: jxd, y: njxd}
  - {id: fz, type: multiplier, x: jzd, y: njzd}
  - {id: kfy, type: pot, setting: 0.5, input: fy, realises: "wfy"}
  - {id: kfx, type: pot, setting: 0.5, input: fx, realises: "wfx"}
  - {id: kfz, type: pot, setting: 0.5, input: fz, realises: "wfz"}
  - {id: wy, type: integrator, inputs: [kfy], represents: "wy"}
  - {id: wx, type: integrator, inputs: [kfx], represents: "wx"}
  - {id: wz, type: integrator, inputs: [kfz], represents: "wz"}
