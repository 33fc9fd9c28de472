# Run tape written by 'hybridsim tape build' — rebuild it from the problem file.
runtape: 1
name: harmonic oscillator
description: 'built by ''hybridsim tape build'' from harmonic.yaml: x'''' = -omega^2 x; exact solution
  x = x0 cos(omega t).'
patchboard: ../../../patchboards/scaled/harmonic.yaml
time_scale: 100.0
pots:
  kx: 1.0
  kv: 1.0
ics:
  v: 0.0
  x: 0.8
params:
  v:
    rate: 100.0
  x:
    rate: 100.0
dacs: {}
run:
  length: 10.0
  step: 0.005
  interrupt: 0.5
  method: rk4
  record_every: 4
  record:
  - v
  - x
output: ../../../out/harmonic_problem
problem: ../harmonic.yaml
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
    v: 100.0
    x: 100.0
  equations:
  - d[v]/1/dt = -(100/100)·(1.0000·[x]/1)      v
  - d[x]/1/dt = -(100/100)·(1.0000·[-(v)]/1)      x
  - '[-(v)]/1 = -([v]/1)      negv'
  warnings: []
  notes:
  - every pot is exactly settable at its resolution (2 of 2)
pot_tolerance: 0.001
pot_listing:
- id: kx
  kind: pot
  feeds: v
  expression: omega**2
  value: 1.0
  setting: 1.0
  gain: 1.0
  flag: ok
  advice: ''
  requested: 1.0
  dialled: 1.0
  error: 0.0
  resolution: 0.0001
- id: kv
  kind: pot
  feeds: x
  expression: '1'
  value: 1.0
  setting: 1.0
  gain: 1.0
  flag: ok
  advice: ''
  requested: 1.0
  dialled: 1.0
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
      derivative: -0.5
    x:
      output: 0.5
      derivative: -0.4
    negv:
      output: 0.4
    kx:
      output: 0.5
    kv:
      output: 0.4
dynamic_check:
  length: 10.0
  tolerance: 0.1
  variables:
  - v
  - x
  reference: harmonic_check.csv
  coefficients: continuous
  digital_simulation:
    method: DOP853
    rtol: 1.0e-10
    atol: 1.0e-12
