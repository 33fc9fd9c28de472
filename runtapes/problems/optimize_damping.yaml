problem: 1
name: damping optimisation
description: |
  x'' + c x' + k x = 0 with k = 0.5, x(0) = 0.8.  Choose the damping pot c to minimise
  J = ∫ x² dt over 40 s.  Analytically J = x0²·(1/(2c) + c/(2k)), least at c = √k = 0.7071.
  A grid of 9 settings, then the gradient search from the best of them.
  Numbers: chosen (a textbook example with a closed-form optimum).
patchboard: ../../patchboards/scaled/damping_opt.yaml
states:
  x: {unit: m, ic: 0.8, max: 1.0}
  v: {unit: m/s, ic: 0.0, max: 1.0}
constants: {k: 0.5, c: 0.2}
equations:
  x: "v"
  v: "-k*x - c*v"
time_scale: 1
run: {length: 40.0, step: 0.01, method: rk4, interrupt: 1.0, record: [x, v], record_every: 2}
scaling: {rates: auto}
static_check: {ics: test, tolerance: 0.001}
dynamic_check: {tolerance: 0.1}
optimize:
  parameters:
    - {pot: kc, low: 0.05, high: 1.0, grid: 9}
  index:
    - {integral: "x**2"}
  gradient: {max_iter: 20, tol: 1.0e-7, step: 1.0e-3}
output: ../../out/optimize_damping
tape: ../optimize_damping.yaml
