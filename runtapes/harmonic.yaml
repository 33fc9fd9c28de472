runtape: 1
name: harmonic oscillator
description: x'' = -x, x(0) = 0.5 MU; exact solution x = 0.5 cos t.
patchboard: ../patchboards/harmonic.yaml
time_scale: 1
pots: {kx: 1.0}
ics: {x: 0.5, v: 0.0}
run:
  length: 20.0
  step: 0.01
  method: rk4
  interrupt: 1.0
  record: [x, v]
  record_every: 5
output: ../out/harmonic
