# Run tape written by 'hybridsim tape build' — rebuild it from the problem file.
runtape: 1
name: minimax PD design
description: 'built by ''hybridsim tape build'' from optimize_minimax.yaml: A PD controller (pots k1,
  k2) for a spring-mass plant whose stiffness kp is uncertain:

  soft (0.1) or stiff (0.6).  J = ∫ (x² + 0.5 v² + 2 u²) dt is scored under both

  conditions and the worse one is minimised (seed 000 §2.5, minimax desensitisation).

  Numbers: chosen (nominal kp = 0.3, start gains 0.5).'
patchboard: ../patchboards/scaled/pd_plant.yaml
time_scale: 1.0
pots:
  kp: 0.3
  k1: 0.5
  k2: 0.5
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
  length: 30.0
  step: 0.01
  method: rk4
  interrupt: 1.0
  record:
  - x
  - v
  - u
  record_every: 2
output: ../out/optimize_minimax
problem: problems/optimize_minimax.yaml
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
    u:
      represents: -(K1*x + K2*v)
      scale: 1.0
      from: given
    nu:
      represents: -(-(K1*x + K2*v))
      scale: 1.0
      from: as 'u'
  rates:
    v: 1.0
    x: 1.0
  equations:
  - d[v]/1/dt = -(1/1)·(0.3000·[x]/1 + [-(-(K1*x + K2*v))]/1)      v
  - d[x]/1/dt = -(1/1)·([-(v)]/1)      x
  - '[-(v)]/1 = -([v]/1)      negv'
  - '[-(K1*x + K2*v)]/1 = -(0.5000·[x]/1 + 0.5000·[v]/1)      u'
  - '[-(-(K1*x + K2*v))]/1 = -([-(K1*x + K2*v)]/1)      nu'
  warnings: []
  notes:
  - every pot is exactly settable at its resolution (3 of 3)
pot_tolerance: 0.001
pot_listing:
- id: kp
  kind: pot
  feeds: v
  expression: kp
  value: 0.3
  setting: 0.3
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.3
  dialled: 0.3
  error: 0.0
  resolution: 0.0001
- id: k1
  kind: pot
  feeds: u
  expression: K1
  value: 0.5
  setting: 0.5
  gain: 1.0
  flag: ok
  advice: ''
  requested: 0.5
  dialled: 0.5
  error: 0.0
  resolution: 0.0001
- id: k2
  kind: pot
  feeds: u
  expression: K2
  value: 0.5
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
    v: -0.4
    x: 0.5
  states:
    x: 0.5
    v: -0.4
  dacs: {}
  expected:
    v:
      output: -0.4
      derivative: -0.2
    x:
      output: 0.5
      derivative: -0.4
    negv:
      output: 0.4
    u:
      output: -0.05
    nu:
      output: 0.05
    kp:
      output: 0.15
    k1:
      output: 0.25
    k2:
      output: -0.2
dynamic_check:
  length: 30.0
  tolerance: 0.1
  variables:
  - x
  - v
  - u
  reference: optimize_minimax_check.csv
  coefficients: continuous
  digital_simulation:
    method: DOP853
    rtol: 1.0e-10
    atol: 1.0e-12
optimize:
  parameters:
  - pot: k1
    low: 0.0
    high: 1.0
    grid: 7
  - pot: k2
    low: 0.05
    high: 1.0
    grid: 7
  index:
  - integral: x**2 + 0.5*v**2 + 2*u**2
  conditions:
  - name: soft plant
    pots:
      kp: 0.1
  - name: stiff plant
    pots:
      kp: 0.6
  gradient:
    max_iter: 25
    tol: 1.0e-08
