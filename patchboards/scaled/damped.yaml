patchboard: damped oscillator (annotated for the scaling program)
description: |
  x'' + 2·zeta·omega·x' + omega²·x = 0.  All inputs to integrators are from pots
  (seed 5.3); the scaling program computes their settings and the integrator rates.
components:
  - {id: v, type: integrator, inputs: [kx, kc], represents: "v"}
  - {id: x, type: integrator, inputs: [kv], represents: "x"}
  - {id: negv, type: inverter, inputs: [v]}
  - {id: kx, type: pot, setting: 0.5, input: x, realises: "omega**2"}
  - {id: kc, type: pot, setting: 0.5, input: v, realises: "2*zeta*omega"}
  - {id: kv, type: pot, setting: 0.5, input: negv}
