patchboard: Van der Pol oscillator (annotated for the scaling program)
description: |
  x'' - mu·(1 - x²)·x' + x = 0.  Two multipliers make x² and x²·v; their
  scales are the products of their inputs' scales.
components:
  - {id: x, type: integrator, inputs: [kxv], represents: "x"}
  - {id: v, type: integrator, inputs: [kmu, {from: knl, gain: 10}, kxx], represents: "v"}
  - {id: negv, type: inverter, inputs: [v]}
  - {id: kxv, type: pot, setting: 0.5, input: negv}
  - {id: kmu, type: pot, setting: 0.5, input: negv, realises: "mu"}
  - {id: x2, type: multiplier, x: x, y: x}
  - {id: x2v, type: multiplier, x: x2, y: v}
  - {id: knl, type: pot, setting: 0.5, input: x2v, realises: "mu"}
  - {id: kxx, type: pot, setting: 0.5, input: x}
