problem: 1
name: damped oscillator
description: x'' + 2 zeta omega x' + omega^2 x = 0 (omega = 2 rad/s, zeta = 0.1).
patchboard: ../../patchboards/scaled/damped.yaml
states:
  x: {unit: m, ic: 0.8, max: 1.0}
  v: {unit: m/s, ic: 0.0}            # max estimated by the digital simulation
constants: {omega: 2.0, zeta: 0.1}
equations:
  x: "v"
  v: "-omega**2*x - 2*zeta*omega*v"
time_scale: 100
run: {length: 10.0, step: 0.002, interrupt: 0.1, method: rk4, record_every: 5}
static_check: {ics: test, tolerance: 0.001}
dynamic_check: {tolerance: 0.1}
output: ../../out/damped_problem
tape: built/damped.yaml
