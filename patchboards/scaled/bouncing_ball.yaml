patchboard: bouncing ball (annotated for the scaling program)
description: |
  y'' = -g + K·p - C·p·y' with the penetration p = max(-y, 0) from a limiter
  (a stiff floor with Hunt-Crossley damping, continuous at contact); a comparator
  lights while the ball is on the floor.
components:
  - {id: y, type: integrator, inputs: [kv], represents: "y"}
  - {id: v, type: integrator, inputs: [kg, {from: kk, gain: 10}, {from: kc, gain: 10}], represents: "v"}
  - {id: negv, type: inverter, inputs: [v]}
  - {id: negy, type: inverter, inputs: [y]}
  - {id: kv, type: pot, setting: 0.5, input: negv}
  - {id: one, type: reference, value: 1.0, represents: "1"}
  - {id: kg, type: pot, setting: 0.5, input: one, realises: "grav"}
  - {id: pen, type: limiter, input: negy, low: 0.0, high: 1.0}
  - {id: negpen, type: inverter, inputs: [pen]}
  - {id: kk, type: pot, setting: 0.5, input: negpen, realises: "K"}
  - {id: pv, type: multiplier, x: pen, y: v}
  - {id: kc, type: pot, setting: 0.5, input: pv, realises: "C"}
  - {id: floor, type: comparator, inputs: [negy], represents: "-y > 0"}
