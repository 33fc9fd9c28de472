patchboard: damping optimisation (annotated for the scaling program)
description: |
  x'' + c·x' + k·x = 0: the wiring of patchboards/damped.yaml with each pot realising one
  constant of the problem (kx = k, kc = c), so that an optimised pot setting maps back to
  the problem's constant and the digital simulation can verify the optimum.
components:
  - {id: v, type: integrator, inputs: [kx, kc], represents: "v"}
  - {id: x, type: integrator, inputs: [negv], represents: "x"}
  - {id: negv, type: inverter, inputs: [v]}
  - {id: kx, type: pot, setting: 0.5, input: x, realises: "k"}
  - {id: kc, type: pot, setting: 0.2, input: v, realises: "c"}
