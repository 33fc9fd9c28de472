patchboard: plant with PD controller
description: |
  A spring-mass plant x'' = -kp·x + u with an uncertain stiffness kp (a pot), under a PD
  law u = -(K1·x + K2·v) (two pots).  The summer 'u' carries the control effort so a
  performance index can weigh it.
components:
  - {id: v, type: integrator, ic: 0.0, inputs: [kp, k1, k2]}
  - {id: x, type: integrator, ic: 0.8, inputs: [negv]}
  - {id: negv, type: inverter, inputs: [v]}
  - {id: kp, type: pot, setting: 0.3, input: x, note: "scaled coefficient plant stiffness"}
  - {id: k1, type: pot, setting: 0.5, input: x, note: "scaled coefficient K1"}
  - {id: k2, type: pot, setting: 0.5, input: v, note: "scaled coefficient K2"}
  - {id: u, type: summer, inputs: [k1, k2], note: "u = -(K1 x + K2 v)"}
