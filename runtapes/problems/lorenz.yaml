problem: 1
name: Lorenz attractor
description: sigma = 10, rho = 28, beta = 8/3; maxima estimated so the attractor stays in range.
patchboard: ../../patchboards/scaled/lorenz.yaml
states:
  x: {ic: 1.0}
  y: {ic: 1.0}
  z: {ic: 1.0}
constants: {sigma: 10.0, rho: 28.0, beta: 8/3}
equations:
  x: "sigma*(y - x)"
  y: "x*(rho - z) - y"
  z: "x*y - beta*z"
time_scale: 100
run: {length: 20.0, step: 0.0005, interrupt: 0.1, method: rk4, record_every: 10}
static_check: {ics: test, tolerance: 0.001}
dynamic_check: {length: 3.0, tolerance: 0.1}   # chaos: a short check case
output: ../../out/lorenz_problem
tape: built/lorenz.yaml
