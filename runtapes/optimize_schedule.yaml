runtape: 1
name: look-ahead gain schedule
description: |
  Seed 000 §2.2-2.3 on a small plant: the damping gain kd(t) is a polygon whose slope on
  each 5 s update interval is chosen by fast-time runs over a 30 s look-ahead from the
  current state (grid of 5 slopes, then gradient search), minimising
  J = ∫ (x² + 20·ud²) dt while the plant stiffness k(t) follows a pulse and a sinusoidal
  gust shakes it: the gain should rise where k(t) passes through resonance (0.64).
patchboard: ../patchboards/scheduled_damper.yaml
dacs:
  kx:
    time: [0, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60]
    values: [0.0517, 0.0617, 0.1060, 0.2387, 0.4994, 0.8066, 0.9500, 0.8066, 0.4994, 0.2387, 0.1060, 0.0617, 0.0517]
  w: {csv: optimize_schedule_gust.csv, column: gust}
run: {length: 60.0, step: 0.01, method: rk4, interrupt: 0.25, record: [x, v, ud, kx], record_every: 5}
optimize:
  schedules:
    - {dac: ud, initial: 0.3, slope_low: -0.08, slope_high: 0.08, grid: 5, low: 0.0, high: 1.0}
  update: 5.0
  lookahead: 30.0
  index:
    - {integral: "x**2 + 20*ud**2"}
  gradient: {max_iter: 6, tol: 1.0e-6, step: 1.0e-2}
output: ../out/optimize_schedule
