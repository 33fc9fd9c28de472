patchboard: gain-scheduled damper (annotated for the scaling program)
description: |
  x'' = -k(t)·x - kd(t)·v + w(t): the wiring of patchboards/scheduled_damper.yaml.  k(t)
  is a multiplying DAC fed from a coefficient table, kd(t) the DAC the optimiser schedules,
  w(t) a forcing DAC (the gust).
components:
  - {id: v, type: integrator, inputs: [kx, ud, w], represents: "v"}
  - {id: x, type: integrator, inputs: [negv], represents: "x"}
  - {id: negv, type: inverter, inputs: [v]}
  - {id: kx, type: dac, input: x, realises: "k"}
  - {id: ud, type: dac, input: v, realises: "kd"}
  - {id: w, type: dac, represents: "w", scale: 1.0}
