patchboard: bouncing ball
description: |
  y'' = -g + contact, contact = K·(-y) - C·y' while y < 0 (a stiff, damped floor).
  g = 9.81 m/s², K = 1000 s⁻², C = 6.32 s⁻¹ (zeta = 0.1: restitution ≈ 0.73).
  Scaled ym = y/1.2 m, vm = v/6 m/s; integrators at rate ×10:
  ym' = 5·vm ;  vm' = -1.635 + 200·max(-ym, 0) - 6.32·vm·[ym < 0].
  The penetration max(-ym, 0) comes from a limiter, the floor contact from a
  comparator driving an electronic switch (damping only on the floor).
components:
  - {id: ym, type: integrator, rate: 10, ic: 0.8333, inputs: [kv]}
  - {id: vm, type: integrator, rate: 10, ic: 0.0, inputs: [kg, {from: kc, gain: 10}, kd]}
  - {id: negv, type: inverter, inputs: [vm]}
  - {id: kv, type: pot, setting: 0.5, input: negv, note: "scaled coefficient Vmax/Ymax/rate"}
  - {id: ref, type: reference, value: 1.0}
  - {id: kg, type: pot, setting: 0.1635, input: ref, note: "scaled coefficient g/Vmax/rate"}
  - {id: negy, type: inverter, inputs: [ym]}
  - {id: pen, type: limiter, input: negy, low: 0.0, high: 1.0, note: "penetration max(-ym, 0)"}
  - {id: kk, type: pot, setting: 0.5, input: pen}
  - {id: contact, type: summer, inputs: [{from: kk, gain: 10}]}
  - {id: kc, type: pot, setting: 0.4, input: contact, note: "scaled coefficient K*Ymax/Vmax/(100*rate)"}
  - {id: floor, type: comparator, inputs: [negy]}
  - {id: zero, type: reference, value: 0.0}
  - {id: damp, type: switch, control: floor, a: vm, b: zero}
  - {id: kd, type: pot, setting: 0.632, input: damp, note: "scaled coefficient C/rate"}
