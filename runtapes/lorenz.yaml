runtape: 1
name: Lorenz attractor
description: sigma = 10, rho = 28, beta = 8/3 from (1, 1, 1), scaled to stay within ±1 MU.
patchboard: ../patchboards/lorenz.yaml
run: {length: 20.0, step: 0.001, method: rk4, interrupt: 0.1, record: [xm, ym, zm], record_every: 10}
output: ../out/lorenz
