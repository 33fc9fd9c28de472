# Run tape written by 'hybridsim tape build' — rebuild it from the problem file.
runtape: 1
name: Mathieu equation
description: 'built by ''hybridsim tape build'' from mathieu.yaml: x'''' + (a - 2q cos 2t) x = 0 (a =
  2, q = 0.5); c(t) tabulated in mathieu_c.csv, fed through a DAC.'
patchboard: ../../../patchboards/scaled/mathieu.yaml
time_scale: 100.0
pots:
  kv: 1.0
ics:
  v: 0.0
  x: 0.5
params:
  v:
    rate: 1000.0
  x:
    rate: 100.0
dacs:
  cx:
    csv: mathieu_tables.csv
    column: cx
    scale: 0.1
run:
  length: 10.0
  step: 0.001
  interrupt: 0.001
  method: rk4
  record_every: 10
  record:
  - v
  - x
output: ../../../out/mathieu_problem
problem: ../mathieu.yaml
scaling:
  margin: 1.2
  maxima:
    x:
      max: 1.0
      from: given
      unit: '-'
    v:
      max: 1.0
      from: 'estimated: peak 0.739 × margin 1.2'
      unit: 1/s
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
    v: 1000.0
    x: 100.0
  equations:
  - d[v]/1/dt = -(1000/100)·(cx(t)·[x]/1)      v
  - d[x]/1/dt = -(100/100)·(1.0000·[-(v)]/1)      x
  - '[-(v)]/1 = -([v]/1)      negv'
  warnings: []
  notes:
  - every pot is exactly settable at its resolution (1 of 1)
pot_tolerance: 0.001
pot_listing:
- id: cx
  kind: dac
  feeds: v
  expression: c
  value: 2.9999987317
  setting: 0.29999987317
  gain: 1.0
  flag: ok
  advice: ''
  lsb: 3.0517578125e-05
  error: 0.000101725303423
  lsb_units: 0.00030517578125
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
  dacs:
    cx: 0.1
  expected:
    v:
      output: -0.4
      derivative: -0.5
    x:
      output: 0.5
      derivative: -0.4
    negv:
      output: 0.4
    cx:
      output: 0.05
    kv:
      output: 0.4
dynamic_check:
  length: 10.0
  tolerance: 0.1
  variables:
  - v
  - x
  reference: mathieu_check.csv
  coefficients: continuous
  digital_simulation:
    method: DOP853
    rtol: 1.0e-10
    atol: 1.0e-12
