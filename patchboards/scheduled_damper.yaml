patchboard: gain-scheduled damper
description: |
  x'' = -k(t)·x - kd(t)·v + w(t): a plant whose stiffness k(t) rises and falls like a
  dynamic-pressure pulse (a DAC fed from a coefficient table), damped by a gain kd(t)
  that the optimiser schedules (a second DAC), and shaken by a gust w(t) = 0.15 sin(0.8 t)
  (a third DAC): resonance comes when k(t) passes 0.64.
components:
  - {id: v, type: integrator, ic: 0.0, inputs: [kx, ud, w]}
  - {id: x, type: integrator, ic: 0.5, inputs: [negv]}
  - {id: negv, type: inverter, inputs: [v]}
  - {id: kx, type: dac, input: x, note: "scaled coefficient k(t)"}
  - {id: ud, type: dac, input: v, note: "scaled coefficient kd(t): the scheduled gain"}
  - {id: w, type: dac, note: "scaled coefficient gust w(t)"}
