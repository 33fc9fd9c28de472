patchboard: Mathieu equation, linear-hold DAC
description: |
  As mathieu.yaml, but the coefficient DAC ramps between the table's rows (hold: linear,
  a first-order hold) instead of a stairstep.
components:
  - {id: v, type: integrator, ic: 0.0, inputs: [{from: cx, gain: 10}]}
  - {id: x, type: integrator, ic: 0.5, inputs: [negv]}
  - {id: negv, type: inverter, inputs: [v]}
  - {id: cx, type: dac, input: x, bits: 16, hold: linear, note: "scaled coefficient c(t)/10, ramped"}
