patchboard: plant with PD controller (annotated for the scaling program)
description: |
  x'' = -kp·x + u, u = -(K1·x + K2·v): the plant of patchboards/pd_plant.yaml with the control
  effort u formed once, on the summer 'u', and fed back through an inverter, so that each pot
  realises one constant of the problem (the scaling program tells kp from K1 by their inputs).
components:
  - {id: v, type: integrator, inputs: [kp, nu], represents: "v"}
  - {id: x, type: integrator, inputs: [negv], represents: "x"}
  - {id: negv, type: inverter, inputs: [v]}
  - {id: kp, type: pot, setting: 0.3, input: x, realises: "kp"}
  - {id: k1, type: pot, setting: 0.5, input: x, realises: "K1"}
  - {id: k2, type: pot, setting: 0.5, input: v, realises: "K2"}
  - {id: u, type: summer, inputs: [k1, k2], represents: "-(K1*x + K2*v)", scale: 1.0}
  - {id: nu, type: inverter, inputs: [u]}
