problem: 1
name: minimax PD design
description: |
  A PD controller (pots k1, k2) for a spring-mass plant whose stiffness kp is uncertain:
  soft (0.1) or stiff (0.6).  J = ∫ (x² + 0.5 v² + 2 u²) dt is scored under both
  conditions and the worse one is minimised (seed 000 §2.5, minimax desensitisation).
  Numbers: chosen (nominal kp = 0.3, start gains 0.5).
patchboard: ../../patchboards/scaled/pd_plant.yaml
states:
  x: {unit: m, ic: 0.8, max: 1.0}
  v: {unit: m/s, ic: 0.0, max: 1.0}
constants: {kp: 0.3, K1: 0.5, K2: 0.5}
equations:
  x: "v"
  v: "-kp*x - (K1*x + K2*v)"
time_scale: 1
run: {length: 30.0, step: 0.01, method: rk4, interrupt: 1.0, record: [x, v, u], record_every: 2}
static_check: {ics: test, tolerance: 0.001}
dynamic_check: {tolerance: 0.1, variables: [x, v, u]}
optimize:
  parameters:
    - {pot: k1, low: 0.0, high: 1.0, grid: 7}
    - {pot: k2, low: 0.05, high: 1.0, grid: 7}
  index:
    - {integral: "x**2 + 0.5*v**2 + 2*u**2"}
  conditions:
    - {name: soft plant, pots: {kp: 0.1}}
    - {name: stiff plant, pots: {kp: 0.6}}
  gradient: {max_iter: 25, tol: 1.0e-8}
output: ../../out/optimize_minimax
tape: ../optimize_minimax.yaml
