# Run tape written by 'hybridsim tape build' — rebuild it from the problem file.
runtape: 1
name: Mathieu equation
description: 'built by ''hybridsim tape build'' from mathieu.yaml: x'''' + (a - 2q cos 2t) x = 0 (a =
  2, q = 0.5); c(t) tabulated in mathieu_c.csv, fed through a DAC.'
patchboard: ../../../patchboards/scaled/mathieu.yaml
time_scale: 100.0
pots:
  kv: 0.89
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
    scale: 0.112359550562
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
      max: 0.89
      from: 'estimated: peak 0.739 × margin 1.2'
      unit: 1/s
  signals:
    v:
      represents: v
      scale: 0.89
      from: max of v
    x:
      represents: x
      scale: 1.0
      from: max of x
    negv:
      represents: -(v)
      scale: 0.89
      from: max of v
  rates:
    v: 1000.0
    x: 100.0
  equations:
  - d[v]/0.89/dt = -(1000/100)·(cx(t)·[x]/1)      v
  - d[x]/1/dt = -(100/100)·(0.8900·[-(v)]/0.89)      x
  - '[-(v)]/0.89 = -([v]/0.89)      negv'
  warnings: []
pot_listing:
- id: cx
  kind: dac
  feeds: v
  expression: c
  value: 2.9999987317
  setting: 0.33707850918
  gain: 1.0
  flag: ok
  advice: ''
- id: kv
  kind: pot
  feeds: x
  expression: '1'
  value: 1.0
  setting: 0.89
  gain: 1.0
  flag: ok
  advice: ''
static_check:
  tolerance: 0.001
  ics:
    v: -0.4
    x: 0.5
  states:
    x: 0.5
    v: -0.356
  dacs:
    cx: 0.112359550562
  expected:
    v:
      output: -0.4
      derivative: -0.561797752809
    x:
      output: 0.5
      derivative: -0.356
    negv:
      output: 0.4
    cx:
      output: 0.0561797752809
    kv:
      output: 0.356
dynamic_check:
  length: 10.0
  tolerance: 0.1
  variables:
  - v
  - x
  reference: mathieu_check.csv
  coefficients: continuous
