problem: 1
name: Mathieu equation
description: x'' + (a - 2q cos 2t) x = 0 (a = 2, q = 0.5); c(t) tabulated in mathieu_c.csv, fed through a DAC.
patchboard: ../../patchboards/scaled/mathieu.yaml
states:
  x: {unit: "-", ic: 0.5, max: 1.0}
  v: {unit: 1/s, ic: 0.0}
coefficients:
  c: {csv: mathieu_c.csv, column: c, time_column: t}
equations:
  x: "v"
  v: "-c*x"
time_scale: 100
run: {length: 10.0, step: 0.001, interrupt: 0.001, method: rk4, record_every: 10}
static_check: {ics: test, tolerance: 0.001}
dynamic_check: {tolerance: 0.1}
output: ../../out/mathieu_problem
tape: built/mathieu.yaml
