problem: 1
name: bouncing ball
description: dropped from 1 m onto a stiff floor with Hunt-Crossley damping (limiter + multiplier), contact lamp from a comparator.
patchboard: ../../patchboards/scaled/bouncing_ball.yaml
states:
  y: {unit: m, ic: 1.0, max: 1.2}
  v: {unit: m/s, ic: 0.0}
constants: {grav: 9.81, K: 400.0, C: 10.0}
equations:
  y: "v"
  v: "-grav + K*max(-y, 0) - C*max(-y, 0)*v"
time_scale: 10
run: {length: 4.0, step: 0.0002, interrupt: 0.1, method: rk4, record_every: 10}
static_check: {ics: {y: -0.02, v: -3.0}, tolerance: 0.001}
dynamic_check: {length: 1.0, tolerance: 0.1}   # the first bounce
output: ../../out/bouncing_ball_problem
tape: built/bouncing_ball.yaml
