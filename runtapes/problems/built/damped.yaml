# Run tape written by 'hybridsim tape build' — rebuild it from the problem file.
runtape: 1
name: damped oscillator
description: 'built by ''hybridsim tape build'' from damped.yaml: x'''' + 2 zeta omega x'' + omega^2 x
  = 0 (omega = 2 rad/s, zeta = 0.1).'
patchboard: ../../../patchboards/scaled/damped.yaml
time_scale: 100.0
pots:
  kx: 0.2
  kc: 0.04
  kv: 0.2
ics:
  v: 0.0
  x: 0.8
params:
  v:
    rate: 1000.0
  x:
    rate: 1000.0
dacs: {}
run:
  length: 10.0
  step: 0.002
  interrupt: 0.1
  method: rk4
  record_every: 5
  record:
  - v
  - x
output: ../../../out/damped_problem
problem: ../damped.yaml
scaling:
  margin: 1.2
  maxima:
    x:
      max: 1.0
      from: given
      unit: m
    v:
      max: 2.0
      from: 'estimated: peak 1.38 × margin 1.2'
      unit: m/s
  signals:
    v:
      represents: v
      scale: 2.0
      from: max of v
    x:
      represents: x
      scale: 1.0
      from: max of x
    negv:
      represents: -(v)
      scale: 2.0
      from: max of v
  rates:
    v: 1000.0
    x: 1000.0
  equations:
  - d[v]/2/dt = -(1000/100)·(0.2000·[x]/1 + 0.0400·[v]/2)      v
  - d[x]/1/dt = -(1000/100)·(0.2000·[-(v)]/2)      x
  - '[-(v)]/2 = -([v]/2)      negv'
  warnings:
  - 'pot ''kc'': poorly scaled (setting below 0.05)'
  notes:
  - every pot is exactly settable at its resolution (3 of 3)
pot_tolerance: 0.001
pot_listing:
- id: kx
  kind: pot
  feeds: v
  expression: omega**2
  value: 4.0
  setting: 0.2
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.2
  dialled: 0.2
  error: 0.0
  resolution: 0.0001
- id: kc
  kind: pot
  feeds: v
  expression: 2*zeta*omega
  value: 0.4
  setting: 0.04
  gain: 1.0
  flag: low
  advice: poorly scaled (setting below 0.05)
  requested: 0.04
  dialled: 0.04
  error: 0.0
  resolution: 0.0001
- id: kv
  kind: pot
  feeds: x
  expression: '1'
  value: 1.0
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
    v: -0.8
  dacs: {}
  expected:
    v:
      output: -0.4
      derivative: -0.84
    x:
      output: 0.5
      derivative: -0.8
    negv:
      output: 0.4
    kx:
      output: 0.1
    kc:
      output: -0.016
    kv:
      output: 0.08
dynamic_check:
  length: 10.0
  tolerance: 0.1
  variables:
  - v
  - x
  reference: damped_check.csv
  coefficients: continuous
  digital_simulation:
    method: DOP853
    rtol: 1.0e-10
    atol: 1.0e-12
