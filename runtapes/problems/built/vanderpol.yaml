# Run tape written by 'hybridsim tape build' — rebuild it from the problem file.
runtape: 1
name: Van der Pol oscillator
description: 'built by ''hybridsim tape build'' from vanderpol.yaml: x'''' - mu (1 - x^2) x'' + x = 0,
  mu = 1; limit cycle of amplitude 2.'
patchboard: ../../../patchboards/scaled/vanderpol.yaml
time_scale: 100.0
pots:
  kxv: 0.2
  kmu: 1.0
  knl: 0.625
  kxx: 0.5
ics:
  x: 0.8
  v: 0.0
params:
  x:
    rate: 1000.0
  v:
    rate: 100.0
dacs: {}
run:
  length: 10.0
  step: 0.002
  interrupt: 0.1
  method: rk4
  record_every: 5
  record:
  - x
  - v
output: ../../../out/vanderpol_problem
problem: ../vanderpol.yaml
scaling:
  margin: 1.2
  maxima:
    x:
      max: 2.5
      from: 'estimated: peak 2.009 × margin 1.2'
      unit: '-'
    v:
      max: 5.0
      from: 'estimated: peak 2.678 × margin 1.2'
      unit: 1/s
  signals:
    x:
      represents: x
      scale: 2.5
      from: max of x
    v:
      represents: v
      scale: 5.0
      from: max of v
    negv:
      represents: -(v)
      scale: 5.0
      from: max of v
    x2:
      represents: (x)*(x)
      scale: 6.25
      from: product of the inputs' scales
    x2v:
      represents: ((x)*(x))*(v)
      scale: 31.25
      from: product of the inputs' scales
  rates:
    x: 1000.0
    v: 100.0
  equations:
  - d[x]/2.5/dt = -(1000/100)·(0.2000·[-(v)]/5)      x
  - d[v]/5/dt = -(100/100)·(1.0000·[-(v)]/5 + 10·0.6250·[((x)*(x))*(v)]/31.25 + 0.5000·[x]/2.5)      v
  - '[-(v)]/5 = -([v]/5)      negv'
  warnings: []
  notes:
  - every pot is exactly settable at its resolution (4 of 4)
pot_tolerance: 0.001
pot_listing:
- id: kxv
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
- id: kmu
  kind: pot
  feeds: v
  expression: mu
  value: 1.0
  setting: 1.0
  gain: 1.0
  flag: ok
  advice: ''
  requested: 1.0
  dialled: 1.0
  error: 0.0
  resolution: 0.0001
- id: knl
  kind: pot
  feeds: v
  expression: mu
  value: 1.0
  setting: 0.625
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.625
  dialled: 0.625
  error: 0.0
  resolution: 0.0001
- id: kxx
  kind: pot
  feeds: v
  expression: '1'
  value: 1.0
  setting: 0.5
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.5
  dialled: 0.5
  error: 0.0
  resolution: 0.0001
static_check:
  tolerance: 0.001
  ics:
    x: 0.5
    v: -0.4
  states:
    x: 1.25
    v: -2.0
  dacs: {}
  expected:
    x:
      output: 0.5
      derivative: -0.8
    v:
      output: -0.4
      derivative: -0.025
    negv:
      output: 0.4
    x2:
      output: 0.25
    x2v:
      output: -0.1
    kxv:
      output: 0.08
    kmu:
      output: 0.4
    knl:
      output: -0.0625
    kxx:
      output: 0.25
dynamic_check:
  length: 10.0
  tolerance: 0.1
  variables:
  - x
  - v
  reference: vanderpol_check.csv
  coefficients: continuous
  digital_simulation:
    method: DOP853
    rtol: 1.0e-10
    atol: 1.0e-12
