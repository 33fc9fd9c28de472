patchboard: bouncing ball with restitution (logic)
description: |
  y'' = -g in flight; at an impact (y crosses 0 downwards) the velocity integrator is
  loaded with -e·v: a comparator on -y drives the integrator's load port, a pot e sets
  load_value = -e·v.  No Python driver: the impact is on the patchboard, and the
  comparator's `locate: true` splits the step at the impact.
  Stand-in numbers (chosen): dropped from 1 m, g = 9.81 m/s², e = 0.8.  Scaled
  ym = y/1.2 m, vm = v/6 m/s; integrators at rate ×10:
  ym' = 5·vm ;  vm' = -1.635 (MU/s), so ym'' = -8.175 MU/s².
  Impact times (closed form): t1 = sqrt(2·0.8333/8.175), t_n = t1·(1 + 2·Σ_{i<n} e^i).
components:
  - {id: ym, type: integrator, rate: 10, ic: 0.8333, inputs: [kv]}
  - {id: vm, type: integrator, rate: 10, ic: 0.0, inputs: [kg], load: impact, load_value: bounce}
  - {id: negv, type: inverter, inputs: [vm]}
  - {id: kv, type: pot, setting: 0.5, input: negv, note: "Vmax/Ymax/rate"}
  - {id: ref, type: reference, value: 1.0}
  - {id: kg, type: pot, setting: 0.1635, input: ref, note: "g/Vmax/rate"}
  - {id: negy, type: inverter, inputs: [ym]}
  - {id: impact, type: comparator, inputs: [negy], locate: true, note: "logic 1 while ym < 0"}
  - {id: bounce, type: pot, setting: 0.8, input: negv, note: "restitution e: load value -e·vm"}
