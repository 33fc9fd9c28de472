patchboard: Mathieu equation, coefficient from a function source
description: |
  x'' + c(t)·x = 0 with c(t) = a - 2q·cos 2t (a = 2, q = 0.5), as mathieu.yaml, but
  c(t)/10 comes from a function source evaluated at every Runge-Kutta stage (no
  stairstep): the run converges at the integrator's fourth order.
components:
  - {id: v, type: integrator, ic: 0.0, inputs: [{from: cx, gain: 10}]}
  - {id: x, type: integrator, ic: 0.5, inputs: [negv]}
  - {id: negv, type: inverter, inputs: [v]}
  - {id: c, type: function, expr: "2 - cos(2*t)", scale: 10, note: "c(t)/10"}
  - {id: cx, type: multiplier, x: c, y: x}
