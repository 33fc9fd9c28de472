patchboard: Mathieu equation
description: |
  x'' + c(t)·x = 0 with c(t) = a - 2q·cos 2t (a = 2, q = 0.5).  The coefficient is a
  multiplying DAC written by the digital side at every interrupt (stairstep), at a
  tenth of its value, with input gain 10.
components:
  - {id: v, type: integrator, ic: 0.0, inputs: [{from: cx, gain: 10}]}
  - {id: x, type: integrator, ic: 0.5, inputs: [negv]}
  - {id: negv, type: inverter, inputs: [v]}
  - {id: cx, type: dac, input: x, bits: 16, note: "scaled coefficient c(t)/10"}
