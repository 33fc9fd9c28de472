# Run tape written by 'hybridsim tape build' — rebuild it from the problem file.
runtape: 1
name: damping optimisation
description: 'built by ''hybridsim tape build'' from optimize_damping.yaml: x'''' + c x'' + k x = 0 with
  k = 0.5, x(0) = 0.8.  Choose the damping pot c to minimise

  J = ∫ x² dt over 40 s.  Analytically J = x0²·(1/(2c) + c/(2k)), least at c = √k = 0.7071.

  A grid of 9 settings, then the gradient search from the best of them.

  Numbers: chosen (a textbook example with a closed-form optimum).'
patchboard: ../patchboards/scaled/damping_opt.yaml
time_scale: 1.0
pots:
  kx: 0.5
  kc: 0.2
ics:
  v: 0.0
  x: 0.8
params:
  v:
    rate: 1.0
  x:
    rate: 1.0
dacs: {}
run:
  length: 40.0
  step: 0.01
  method: rk4
  interrupt: 1.0
  record:
  - x
  - v
  record_every: 2
output: ../out/optimize_damping
problem: problems/optimize_damping.yaml
scaling:
  margin: 1.2
  maxima:
    x:
      max: 1.0
      from: given
      unit: m
    v:
      max: 1.0
      from: given
      unit: m/s
  signals:
    v:
      represents: v
      scale: 1.0
      from: max of v
    x:
      represents: x
      scale: 1.0
      from: max of x
    negv:
      represents: -(v)
      scale: 1.0
      from: max of v
  rates:
    v: 1.0
    x: 1.0
  equations:
  - d[v]/1/dt = -(1/1)·(0.5000·[x]/1 + 0.2000·[v]/1)      v
  - d[x]/1/dt = -(1/1)·([-(v)]/1)      x
  - '[-(v)]/1 = -([v]/1)      negv'
  warnings: []
  notes:
  - every pot is exactly settable at its resolution (2 of 2)
pot_tolerance: 0.001
pot_listing:
- id: kx
  kind: pot
  feeds: v
  expression: k
  value: 0.5
  setting: 0.5
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.5
  dialled: 0.5
  error: 0.0
  resolution: 0.0001
- id: kc
  kind: pot
  feeds: v
  expression: c
  value: 0.2
  setting: 0.2
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.2
  dialled: 0.2
  error: 0.0
  resolution: 0.0001
static_check:
  tolerance: 0.001
  ics:
    v: -0.4
    x: 0.5
  states:
    x: 0.5
    v: -0.4
  dacs: {}
  expected:
    v:
      output: -0.4
      derivative: -0.17
    x:
      output: 0.5
      derivative: -0.4
    negv:
      output: 0.4
    kx:
      output: 0.25
    kc:
      output: -0.08
dynamic_check:
  length: 40.0
  tolerance: 0.1
  variables:
  - v
  - x
  reference: optimize_damping_check.csv
  coefficients: continuous
  digital_simulation:
    method: DOP853
    rtol: 1.0e-10
    atol: 1.0e-12
optimize:
  parameters:
  - pot: kc
    low: 0.05
    high: 1.0
    grid: 9
  index:
  - integral: x**2
  gradient:
    max_iter: 20
    tol: 1.0e-07
    step: 0.001
