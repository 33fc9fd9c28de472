patchboard: Mathieu equation (annotated for the scaling program)
description: |
  x'' + c(t)·x = 0, c(t) = a - 2q·cos 2t tabulated over problem time; c is a
  multiplying DAC written by the digital side at every interrupt (stairstep).
components:
  - {id: v, type: integrator, inputs: [cx], represents: "v"}
  - {id: x, type: integrator, inputs: [kv], represents: "x"}
  - {id: negv, type: inverter, inputs: [v]}
  - {id: cx, type: dac, input: x, bits: 16, realises: "c"}
  - {id: kv, type: pot, setting: 0.5, input: negv}
