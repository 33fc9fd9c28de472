problem: 1
name: harmonic oscillator
description: x'' = -omega^2 x; exact solution x = x0 cos(omega t).
patchboard: ../../patchboards/scaled/harmonic.yaml
states:
  x: {unit: m, ic: 0.8, max: 1.0}
  v: {unit: m/s, ic: 0.0, max: 1.0}
constants: {omega: 1.0}
equations:
  x: "v"
  v: "-omega**2 * x"
time_scale: 100
run: {length: 10.0, step: 0.005, interrupt: 0.5, method: rk4, record_every: 4}
static_check: {ics: test, tolerance: 0.001}
dynamic_check: {tolerance: 0.1}
output: ../../out/harmonic_problem
tape: built/harmonic.yaml
