patchboard: damped oscillator
description: |
  x'' + 2·zeta·omega·x' + omega²·x = 0 with omega = 1 rad/s, zeta = 0.1 (pots kx = omega²,
  kc = 2·zeta·omega).  v = -∫(kx·x + kc·v) dt, x = -∫(-v) dt.
components:
  - {id: v, type: integrator, ic: 0.0, inputs: [kx, kc], represents: "v"}
  - {id: x, type: integrator, ic: 0.8, inputs: [negv], represents: "x"}
  - {id: negv, type: inverter, inputs: [v], represents: "-v"}
  - {id: kx, type: pot, setting: 1.0, input: x, note: "scaled coefficient omega**2"}
  - {id: kc, type: pot, setting: 0.2, input: v, note: "scaled coefficient 2*zeta*omega"}
