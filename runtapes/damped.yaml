runtape: 1
name: damped oscillator
description: x'' + 0.2 x' + x = 0, x(0) = 0.8 MU.
patchboard: ../patchboards/damped.yaml
pots: {kx: 1.0, kc: 0.2}
ics: {x: 0.8, v: 0.0}
run: {length: 30.0, step: 0.01, method: rk4, interrupt: 1.0, record: [x, v], record_every: 5}
output: ../out/damped
