runtape: 1
name: Van der Pol oscillator
description: mu = 1, x(0) = 2 (0.8 MU of 2.5), limit cycle of amplitude ~2.
patchboard: ../patchboards/vanderpol.yaml
run: {length: 30.0, step: 0.005, method: rk4, interrupt: 1.0, record: [xm, vm], record_every: 4}
output: ../out/vanderpol
