# Run tape written by 'hybridsim tape build' — rebuild it from the problem file.
runtape: 1
name: Lorenz attractor
description: 'built by ''hybridsim tape build'' from lorenz.yaml: sigma = 10, rho = 28, beta = 8/3; maxima
  estimated so the attractor stays in range.'
patchboard: ../../../patchboards/scaled/lorenz.yaml
time_scale: 100.0
pots:
  kxy: 0.2
  kxx: 0.1
  kyx: 0.14
  kyxz: 0.5
  kyy: 0.1
  kzxy: 0.125
  kzz: 0.2666666667
ics:
  x: 0.04
  y: 0.02
  z: 0.01
params:
  x:
    rate: 1000.0
  y:
    rate: 1000.0
  z:
    rate: 1000.0
dacs: {}
run:
  length: 20.0
  step: 0.0005
  interrupt: 0.1
  method: rk4
  record_every: 10
  record:
  - x
  - y
  - z
output: ../../../out/lorenz_problem
problem: ../lorenz.yaml
scaling:
  margin: 1.2
  maxima:
    x:
      max: 25.0
      from: 'estimated: peak 19.57 × margin 1.2'
      unit: ''
    y:
      max: 50.0
      from: 'estimated: peak 27.18 × margin 1.2'
      unit: ''
    z:
      max: 100.0
      from: 'estimated: peak 47.84 × margin 1.2'
      unit: ''
  signals:
    x:
      represents: x
      scale: 25.0
      from: max of x
    y:
      represents: y
      scale: 50.0
      from: max of y
    z:
      represents: z
      scale: 100.0
      from: max of z
    negx:
      represents: -(x)
      scale: 25.0
      from: max of x
    negy:
      represents: -(y)
      scale: 50.0
      from: max of y
    xz:
      represents: (x)*(z)
      scale: 2500.0
      from: product of the inputs' scales
    nxy:
      represents: (-(x))*(y)
      scale: 1250.0
      from: product of the inputs' scales
  rates:
    x: 1000.0
    y: 1000.0
    z: 1000.0
  equations:
  - d[x]/25/dt = -(1000/100)·(10·0.2000·[-(y)]/50 + 10·0.1000·[x]/25)      x
  - d[y]/50/dt = -(1000/100)·(10·0.1400·[-(x)]/25 + 10·0.5000·[(x)*(z)]/2500 + 0.1000·[y]/50)      y
  - d[z]/100/dt = -(1000/100)·(10·0.1250·[(-(x))*(y)]/1250 + 0.2667·[z]/100)      z
  - '[-(x)]/25 = -([x]/25)      negx'
  - '[-(y)]/50 = -([y]/50)      negy'
  warnings: []
  notes:
  - '6 of 7 pots exactly settable with round scale factors; cannot for ''kzz'' (0.266667 → 0.2667, 0.00013
    relative): the coefficients themselves are not round numbers'
pot_tolerance: 0.001
pot_listing:
- id: kxy
  kind: pot
  feeds: x
  expression: sigma
  value: 10.0
  setting: 0.2
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.2
  dialled: 0.2
  error: 0.0
  resolution: 0.0001
- id: kxx
  kind: pot
  feeds: x
  expression: sigma
  value: 10.0
  setting: 0.1
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.1
  dialled: 0.1
  error: 0.0
  resolution: 0.0001
- id: kyx
  kind: pot
  feeds: y
  expression: rho
  value: 28.0
  setting: 0.14
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.14
  dialled: 0.14
  error: 0.0
  resolution: 0.0001
- id: kyxz
  kind: pot
  feeds: y
  expression: '1'
  value: 1.0
  setting: 0.5
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.5
  dialled: 0.5
  error: 0.0
  resolution: 0.0001
- id: kyy
  kind: pot
  feeds: y
  expression: '1'
  value: 1.0
  setting: 0.1
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.1
  dialled: 0.1
  error: 0.0
  resolution: 0.0001
- id: kzxy
  kind: pot
  feeds: z
  expression: '1'
  value: 1.0
  setting: 0.125
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.125
  dialled: 0.125
  error: 0.0
  resolution: 0.0001
- id: kzz
  kind: pot
  feeds: z
  expression: beta
  value: 2.66666666667
  setting: 0.266666666667
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.266666666667
  dialled: 0.2667
  error: 0.000125
  resolution: 0.0001
static_check:
  tolerance: 0.001
  ics:
    x: 0.5
    y: -0.4
    z: 0.3
  states:
    x: 12.5
    y: -20.0
    z: 30.0
  dacs: {}
  expected:
    x:
      output: 0.5
      derivative: -13.0
    y:
      output: -0.4
      derivative: -0.1
    z:
      output: 0.3
      derivative: -3.3
    negx:
      output: -0.5
    negy:
      output: 0.4
    xz:
      output: 0.15
    nxy:
      output: 0.2
    kxy:
      output: 0.08
    kxx:
      output: 0.05
    kyx:
      output: -0.07
    kyxz:
      output: 0.075
    kyy:
      output: -0.04
    kzxy:
      output: 0.025
    kzz:
      output: 0.08
dynamic_check:
  length: 3.0
  tolerance: 0.1
  variables:
  - x
  - y
  - z
  reference: lorenz_check.csv
  coefficients: continuous
  digital_simulation:
    method: DOP853
    rtol: 1.0e-10
    atol: 1.0e-12
