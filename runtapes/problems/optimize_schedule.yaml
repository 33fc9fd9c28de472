problem: 1
name: look-ahead gain schedule
description: |
  Seed 000 §2.2-2.3 on a small plant: the damping gain kd(t) is a polygon whose slope on
  each 5 s update interval is chosen by fast-time runs over a 30 s look-ahead from the
  current state (grid of 5 slopes, then gradient search), minimising
  J = ∫ (x² + 20·ud²) dt while the plant stiffness k(t) follows a pulse and a sinusoidal
  gust w = 0.15 sin(0.8 t) shakes it (entering as −w, as the DAC feeds the inverting integrator): the gain should rise where k(t) passes through
  resonance (0.64).  Numbers: chosen (a dynamic-pressure-like pulse, plausible in shape).
patchboard: ../../patchboards/scaled/scheduled_damper.yaml
states:
  x: {unit: m, ic: 0.5, max: 1.0}
  v: {unit: m/s, ic: 0.0, max: 1.0}
coefficients:
  k:
    time: [0, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60]
    values: [0.0517, 0.0617, 0.1060, 0.2387, 0.4994, 0.8066, 0.9500, 0.8066, 0.4994, 0.2387, 0.1060, 0.0617, 0.0517]
  kd: "0.3"
inputs:
  w: "0.15*sin(0.8*t)"
equations:
  x: "v"
  v: "-k*x - kd*v - w"
time_scale: 1
run: {length: 60.0, step: 0.01, method: rk4, interrupt: 0.25, record: [x, v, ud, kx], record_every: 5}
static_check: {ics: test, tolerance: 0.001}
dynamic_check: {tolerance: 0.1, coefficients: stairstep, variables: [x, v]}
optimize:
  schedules:
    - {dac: ud, initial: 0.3, slope_low: -0.08, slope_high: 0.08, grid: 5, low: 0.0, high: 1.0}
  update: 5.0
  lookahead: 30.0
  index:
    - {integral: "x**2 + 20*ud**2"}
  gradient: {max_iter: 6, tol: 1.0e-6, step: 1.0e-2}
output: ../../out/optimize_schedule
tape: ../optimize_schedule.yaml
