# Run tape written by 'hybridsim tape build' — rebuild it from the problem file.
runtape: 1
name: bouncing ball
description: 'built by ''hybridsim tape build'' from bouncing_ball.yaml: dropped from 1 m onto a stiff
  floor with Hunt-Crossley damping (limiter + multiplier), contact lamp from a comparator.'
patchboard: ../../../patchboards/scaled/bouncing_ball.yaml
time_scale: 10.0
pots:
  kv: 0.8333333333
  kg: 0.0981
  kk: 0.48
  kc: 0.12
ics:
  y: 0.833333333333
  v: 0.0
params:
  y:
    rate: 100.0
  v:
    rate: 100.0
dacs: {}
run:
  length: 4.0
  step: 0.0002
  interrupt: 0.1
  method: rk4
  record_every: 10
  record:
  - y
  - v
output: ../../../out/bouncing_ball_problem
problem: ../bouncing_ball.yaml
scaling:
  margin: 1.2
  maxima:
    y:
      max: 1.2
      from: given
      unit: m
    v:
      max: 10.0
      from: 'estimated: peak 4.454 × margin 1.2'
      unit: m/s
  signals:
    y:
      represents: y
      scale: 1.2
      from: max of y
    v:
      represents: v
      scale: 10.0
      from: max of v
    negv:
      represents: -(v)
      scale: 10.0
      from: max of v
    negy:
      represents: -(y)
      scale: 1.2
      from: max of y
    one:
      represents: '1'
      scale: 1.0
      from: reference value
    pen:
      represents: limit(-(y), 0.0, 1.2)
      scale: 1.2
      from: as 'negy'
    negpen:
      represents: -(limit(-(y), 0.0, 1.2))
      scale: 1.2
      from: as 'pen'
    pv:
      represents: (limit(-(y), 0.0, 1.2))*(v)
      scale: 12.0
      from: product of the inputs' scales
    floor:
      represents: -y > 0
      scale: 1.0
      from: logic level
  rates:
    y: 100.0
    v: 100.0
  equations:
  - d[y]/1.2/dt = -(100/10)·(0.8333·[-(v)]/10)      y
  - d[v]/10/dt = -(100/10)·(0.0981·[1]/1 + 10·0.4800·[-(limit(-(y), 0.0, 1.2))]/1.2 + 10·0.1200·[(limit(-(y),
    0.0, 1.2))*(v)]/12)      v
  - '[-(v)]/10 = -([v]/10)      negv'
  - '[-(y)]/1.2 = -([y]/1.2)      negy'
  - '[-(limit(-(y), 0.0, 1.2))]/1.2 = -([limit(-(y), 0.0, 1.2)]/1.2)      negpen'
  warnings: []
  notes:
  - '3 of 4 pots exactly settable with round scale factors; cannot for ''kv'' (0.833333 → 0.8333, 4e-05
    relative): the coefficients or the given maxima (y = 1.2) are not round numbers'
pot_tolerance: 0.001
pot_listing:
- id: kv
  kind: pot
  feeds: y
  expression: '1'
  value: 1.0
  setting: 0.833333333333
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.833333333333
  dialled: 0.8333
  error: 4.0e-05
  resolution: 0.0001
- id: kg
  kind: pot
  feeds: v
  expression: grav
  value: 9.81
  setting: 0.0981
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.0981
  dialled: 0.0981
  error: 0.0
  resolution: 0.0001
- id: kk
  kind: pot
  feeds: v
  expression: K
  value: 400.0
  setting: 0.48
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.48
  dialled: 0.48
  error: 0.0
  resolution: 0.0001
- id: kc
  kind: pot
  feeds: v
  expression: C
  value: 10.0
  setting: 0.12
  gain: 10.0
  flag: ok
  advice: ''
  requested: 0.12
  dialled: 0.12
  error: 0.0
  resolution: 0.0001
static_check:
  tolerance: 0.001
  ics:
    y: -0.0166666666667
    v: -0.3
  states:
    y: -0.02
    v: -3.0
  dacs: {}
  expected:
    y:
      output: -0.0166666666667
      derivative: -2.5
    v:
      output: -0.3
      derivative: -0.121
    negv:
      output: 0.3
    negy:
      output: 0.0166666666667
    one:
      output: 1.0
    pen:
      output: 0.0166666666667
    negpen:
      output: -0.0166666666667
    pv:
      output: -0.005
    floor:
      output: 1.0
    kv:
      output: 0.25
    kg:
      output: 0.0981
    kk:
      output: -0.008
    kc:
      output: -0.0006
dynamic_check:
  length: 1.0
  tolerance: 0.1
  variables:
  - y
  - v
  reference: bouncing_ball_check.csv
  coefficients: continuous
  digital_simulation:
    method: DOP853
    rtol: 1.0e-10
    atol: 1.0e-12
