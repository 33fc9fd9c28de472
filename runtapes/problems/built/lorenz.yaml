# Run tape written by 'hybridsim tape build' — rebuild it from the problem file.
runtape: 1
name: Lorenz attractor
description: 'built by ''hybridsim tape build'' from lorenz.yaml: sigma = 10, rho = 28, beta = 8/3; maxima
  estimated so the attractor stays in range.'
patchboard: ../../../patchboards/scaled/lorenz.yaml
time_scale: 100.0
pots:
  kxy: 0.1375
  kxx: 0.1
  kyx: 0.2036363636
  kyxz: 0.4218181818
  kyy: 0.1
  kzxy: 0.1365517241
  kzz: 0.2666666667
ics:
  x: 0.0416666666667
  y: 0.030303030303
  z: 0.0172413793103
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
      max: 24.0
      from: 'estimated: peak 19.57 × margin 1.2'
      unit: ''
    y:
      max: 33.0
      from: 'estimated: peak 27.18 × margin 1.2'
      unit: ''
    z:
      max: 58.0
      from: 'estimated: peak 47.84 × margin 1.2'
      unit: ''
  signals:
    x:
      represents: x
      scale: 24.0
      from: max of x
    y:
      represents: y
      scale: 33.0
      from: max of y
    z:
      represents: z
      scale: 58.0
      from: max of z
    negx:
      represents: -(x)
      scale: 24.0
      from: max of x
    negy:
      represents: -(y)
      scale: 33.0
      from: max of y
    xz:
      represents: (x)*(z)
      scale: 1392.0
      from: product of the inputs' scales
    nxy:
      represents: (-(x))*(y)
      scale: 792.0
      from: product of the inputs' scales
  rates:
    x: 1000.0
    y: 1000.0
    z: 1000.0
  equations:
  - d[x]/24/dt = -(1000/100)·(10·0.1375·[-(y)]/33 + 10·0.1000·[x]/24)      x
  - d[y]/33/dt = -(1000/100)·(10·0.2036·[-(x)]/24 + 10·0.4218·[(x)*(z)]/1392 + 0.1000·[y]/33)      y
  - d[z]/58/dt = -(1000/100)·(10·0.1366·[(-(x))*(y)]/792 + 0.2667·[z]/58)      z
  - '[-(x)]/24 = -([x]/24)      negx'
  - '[-(y)]/33 = -([y]/33)      negy'
  warnings: []
pot_listing:
- id: kxy
  kind: pot
  feeds: x
  expression: sigma
  value: 10.0
  setting: 0.1375
  gain: 10.0
  flag: ok
  advice: ''
- id: kxx
  kind: pot
  feeds: x
  expression: sigma
  value: 10.0
  setting: 0.1
  gain: 10.0
  flag: ok
  advice: ''
- id: kyx
  kind: pot
  feeds: y
  expression: rho
  value: 28.0
  setting: 0.203636363636
  gain: 10.0
  flag: ok
  advice: ''
- id: kyxz
  kind: pot
  feeds: y
  expression: '1'
  value: 1.0
  setting: 0.421818181818
  gain: 10.0
  flag: ok
  advice: ''
- id: kyy
  kind: pot
  feeds: y
  expression: '1'
  value: 1.0
  setting: 0.1
  gain: 1.0
  flag: ok
  advice: ''
- id: kzxy
  kind: pot
  feeds: z
  expression: '1'
  value: 1.0
  setting: 0.136551724138
  gain: 10.0
  flag: ok
  advice: ''
- id: kzz
  kind: pot
  feeds: z
  expression: beta
  value: 2.66666666667
  setting: 0.266666666667
  gain: 1.0
  flag: ok
  advice: ''
static_check:
  tolerance: 0.001
  ics:
    x: 0.5
    y: -0.4
    z: 0.3
  states:
    x: 12.0
    y: -13.2
    z: 17.4
  dacs: {}
  expected:
    x:
      output: 0.5
      derivative: -10.5
    y:
      output: -0.4
      derivative: 4.25454545455
    z:
      output: 0.3
      derivative: -3.53103448276
    negx:
      output: -0.5
    negy:
      output: 0.4
    xz:
      output: 0.15
    nxy:
      output: 0.2
    kxy:
      output: 0.055
    kxx:
      output: 0.05
    kyx:
      output: -0.101818181818
    kyxz:
      output: 0.0632727272727
    kyy:
      output: -0.04
    kzxy:
      output: 0.0273103448276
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
