# Run tape written by 'hybridsim tape build' — rebuild it from the problem file.
runtape: 1
name: Van der Pol oscillator
description: 'built by ''hybridsim tape build'' from vanderpol.yaml: x'''' - mu (1 - x^2) x'' + x = 0,
  mu = 1; limit cycle of amplitude 2.'
patchboard: ../../../patchboards/scaled/vanderpol.yaml
time_scale: 100.0
pots:
  kxv: 0.132
  kmu: 1.0
  knl: 0.625
  kxx: 0.7575757576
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
      max: 3.3
      from: 'estimated: peak 2.678 × margin 1.2'
      unit: 1/s
  signals:
    x:
      represents: x
      scale: 2.5
      from: max of x
    v:
      represents: v
      scale: 3.3
      from: max of v
    negv:
      represents: -(v)
      scale: 3.3
      from: max of v
    x2:
      represents: (x)*(x)
      scale: 6.25
      from: product of the inputs' scales
    x2v:
      represents: ((x)*(x))*(v)
      scale: 20.625
      from: product of the inputs' scales
  rates:
    x: 1000.0
    v: 100.0
  equations:
  - d[x]/2.5/dt = -(1000/100)·(0.1320·[-(v)]/3.3)      x
  - d[v]/3.3/dt = -(100/100)·(1.0000·[-(v)]/3.3 + 10·0.6250·[((x)*(x))*(v)]/20.62 + 0.7576·[x]/2.5)      v
  - '[-(v)]/3.3 = -([v]/3.3)      negv'
  warnings: []
pot_listing:
- id: kxv
  kind: pot
  feeds: x
  expression: '1'
  value: 1.0
  setting: 0.132
  gain: 1.0
  flag: ok
  advice: ''
- id: kmu
  kind: pot
  feeds: v
  expression: mu
  value: 1.0
  setting: 1.0
  gain: 1.0
  flag: ok
  advice: ''
- id: knl
  kind: pot
  feeds: v
  expression: mu
  value: 1.0
  setting: 0.625
  gain: 10.0
  flag: ok
  advice: ''
- id: kxx
  kind: pot
  feeds: v
  expression: '1'
  value: 1.0
  setting: 0.757575757576
  gain: 1.0
  flag: ok
  advice: ''
static_check:
  tolerance: 0.001
  ics:
    x: 0.5
    v: -0.4
  states:
    x: 1.25
    v: -1.32
  dacs: {}
  expected:
    x:
      output: 0.5
      derivative: -0.528
    v:
      output: -0.4
      derivative: -0.153787878788
    negv:
      output: 0.4
    x2:
      output: 0.25
    x2v:
      output: -0.1
    kxv:
      output: 0.0528
    kmu:
      output: 0.4
    knl:
      output: -0.0625
    kxx:
      output: 0.378787878788
dynamic_check:
  length: 10.0
  tolerance: 0.1
  variables:
  - x
  - v
  reference: vanderpol_check.csv
  coefficients: continuous
