problem: 1
name: Van der Pol oscillator
description: x'' - mu (1 - x^2) x' + x = 0, mu = 1; limit cycle of amplitude 2.
patchboard: ../../patchboards/scaled/vanderpol.yaml
states:
  x: {unit: "-", ic: 2.0}
  v: {unit: 1/s, ic: 0.0}
constants: {mu: 1.0}
equations:
  x: "v"
  v: "mu*(1 - x**2)*v - x"
time_scale: 100
run: {length: 10.0, step: 0.002, interrupt: 0.1, method: rk4, record_every: 5}
static_check: {ics: test, tolerance: 0.001}
dynamic_check: {tolerance: 0.1}
output: ../../out/vanderpol_problem
tape: built/vanderpol.yaml
