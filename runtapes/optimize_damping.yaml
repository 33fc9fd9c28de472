runtape: 1
name: damping optimisation
description: |
  x'' + c x' + k x = 0 with k = 0.5, x(0) = 0.8 MU.  Choose the damping pot c to minimise
  J = ∫ x² dt over 40 s.  Analytically J = x0²·(1/(2c) + c/(2k)), least at c = √k = 0.7071.
  A grid of 9 settings, then the gradient search from the best of them.
patchboard: ../patchboards/damped.yaml
pots: {kx: 0.5, kc: 0.2}
ics: {x: 0.8, v: 0.0}
run: {length: 40.0, step: 0.01, method: rk4, interrupt: 1.0, record: [x, v], record_every: 2}
optimize:
  parameters:
    - {pot: kc, low: 0.05, high: 1.0, grid: 9}
  index:
    - {integral: "x**2"}
  gradient: {max_iter: 20, tol: 1.0e-7, step: 1.0e-3}
output: ../out/optimize_damping
