# The benchmark's reference workload (../../../shared/benchmarks/reference-workload.md) as a
# problem in physical units, patched automatically from its equations.  Every number is the
# spec's: XMAX, x(0), the A and B sparsity (coefficient a_r_c multiplies state c in row r,
# b_r_c input c), the relay gains k, dead-bands d and hysteresis h (deg), the flap law and its
# limit.  The 43 coefficient tables are the spec's (rng 12345), as written to
# ../reentry_ref_tables.csv by benchmarks/make_reference.py, held at row k over [k, k+1) s.
problem: 1
name: reentry_ref (automatic patch)
description: 10-state LTV re-entry small-perturbation model, 43 time-varying coefficients through multiplying DACs, 3 reaction-jet relays, 1 flap limiter.
patch: auto
patchboard: ../../patchboards/auto/reentry_ref.yaml
states:
  du: {ic: 0.0, max: 200.0}
  alpha: {ic: 0.02, max: 0.2}
  q: {ic: 0.0, max: 0.2}
  theta: {ic: 0.05, max: 0.2}
  beta: {ic: 0.01, max: 0.1}
  p: {ic: 0.02, max: 0.2}
  r: {ic: 0.0, max: 0.2}
  phi: {ic: 0.1, max: 0.5}
  psi: {ic: -0.05, max: 0.5}
  dh: {ic: 0.0, max: 20000.0}
constants: {deg: pi/180}
coefficients:
  a_0_0: {csv: ../reentry_ref_tables.csv, column: a_0_0}
  a_0_1: {csv: ../reentry_ref_tables.csv, column: a_0_1}
  a_0_3: {csv: ../reentry_ref_tables.csv, column: a_0_3}
  a_0_9: {csv: ../reentry_ref_tables.csv, column: a_0_9}
  a_1_0: {csv: ../reentry_ref_tables.csv, column: a_1_0}
  a_1_1: {csv: ../reentry_ref_tables.csv, column: a_1_1}
  a_1_2: {csv: ../reentry_ref_tables.csv, column: a_1_2}
  a_1_3: {csv: ../reentry_ref_tables.csv, column: a_1_3}
  a_1_9: {csv: ../reentry_ref_tables.csv, column: a_1_9}
  a_2_0: {csv: ../reentry_ref_tables.csv, column: a_2_0}
  a_2_1: {csv: ../reentry_ref_tables.csv, column: a_2_1}
  a_2_2: {csv: ../reentry_ref_tables.csv, column: a_2_2}
  a_2_5: {csv: ../reentry_ref_tables.csv, column: a_2_5}
  a_3_2: {csv: ../reentry_ref_tables.csv, column: a_3_2}
  a_3_6: {csv: ../reentry_ref_tables.csv, column: a_3_6}
  a_4_1: {csv: ../reentry_ref_tables.csv, column: a_4_1}
  a_4_4: {csv: ../reentry_ref_tables.csv, column: a_4_4}
  a_4_5: {csv: ../reentry_ref_tables.csv, column: a_4_5}
  a_4_6: {csv: ../reentry_ref_tables.csv, column: a_4_6}
  a_4_7: {csv: ../reentry_ref_tables.csv, column: a_4_7}
  a_5_2: {csv: ../reentry_ref_tables.csv, column: a_5_2}
  a_5_4: {csv: ../reentry_ref_tables.csv, column: a_5_4}
  a_5_5: {csv: ../reentry_ref_tables.csv, column: a_5_5}
  a_5_6: {csv: ../reentry_ref_tables.csv, column: a_5_6}
  a_6_2: {csv: ../reentry_ref_tables.csv, column: a_6_2}
  a_6_4: {csv: ../reentry_ref_tables.csv, column: a_6_4}
  a_6_5: {csv: ../reentry_ref_tables.csv, column: a_6_5}
  a_6_6: {csv: ../reentry_ref_tables.csv, column: a_6_6}
  a_7_2: {csv: ../reentry_ref_tables.csv, column: a_7_2}
  a_7_5: {csv: ../reentry_ref_tables.csv, column: a_7_5}
  a_7_6: {csv: ../reentry_ref_tables.csv, column: a_7_6}
  a_8_2: {csv: ../reentry_ref_tables.csv, column: a_8_2}
  a_8_6: {csv: ../reentry_ref_tables.csv, column: a_8_6}
  a_9_1: {csv: ../reentry_ref_tables.csv, column: a_9_1}
  a_9_3: {csv: ../reentry_ref_tables.csv, column: a_9_3}
  b_2_0: {csv: ../reentry_ref_tables.csv, column: b_2_0}
  b_2_3: {csv: ../reentry_ref_tables.csv, column: b_2_3}
  b_2_4: {csv: ../reentry_ref_tables.csv, column: b_2_4}
  b_5_1: {csv: ../reentry_ref_tables.csv, column: b_5_1}
  b_5_2: {csv: ../reentry_ref_tables.csv, column: b_5_2}
  b_5_4: {csv: ../reentry_ref_tables.csv, column: b_5_4}
  b_6_1: {csv: ../reentry_ref_tables.csv, column: b_6_1}
  b_6_2: {csv: ../reentry_ref_tables.csv, column: b_6_2}
define:
  u0: "-relay(theta + 1.0*q, 0.5*deg, 0.1*deg, 1)"   # pitch jets
  u1: "-relay(phi + 0.8*p, 1.0*deg, 0.2*deg, 1)"   # roll jets
  u2: "-relay(psi + 1.0*r, 0.5*deg, 0.1*deg, 1)"   # yaw jets
  u3: "limit(2.0*alpha + 0.5*q, -0.05, 0.05)"   # flap
equations:
  du: "a_0_0*du + a_0_1*alpha + a_0_3*theta + a_0_9*dh"
  alpha: "a_1_0*du + a_1_1*alpha + a_1_2*q + a_1_3*theta + a_1_9*dh"
  q: "a_2_0*du + a_2_1*alpha + a_2_2*q + a_2_5*p + b_2_0*u0 + b_2_3*u3 + b_2_4"
  theta: "a_3_2*q + a_3_6*r"
  beta: "a_4_1*alpha + a_4_4*beta + a_4_5*p + a_4_6*r + a_4_7*phi"
  p: "a_5_2*q + a_5_4*beta + a_5_5*p + a_5_6*r + b_5_1*u1 + b_5_2*u2 + b_5_4"
  r: "a_6_2*q + a_6_4*beta + a_6_5*p + a_6_6*r + b_6_1*u1 + b_6_2*u2"
  phi: "a_7_2*q + a_7_5*p + a_7_6*r"
  psi: "a_8_2*q + a_8_6*r"
  dh: "a_9_1*alpha + a_9_3*theta"
time_scale: 1
run: {length: 395.0, step: 0.001, interrupt: 1.0, method: rk4, record_every: 1000}
scaling: {estimate_length: 20}   # the digital simulation of the whole 395 s takes minutes
autopatch: {dac_bits: 32, pot_resolution: 0}   # the spec computes in exact arithmetic
static_check: {ics: test, tolerance: 0.001}
dynamic_check: {length: 5.0, tolerance: 1.0, coefficients: stairstep}   # relays switch on step boundaries (O(h)): 0.6 % FS at h = 1 ms, 0.05 % at 0.1 ms
output: ../../out/reentry_ref_auto
tape: built/reentry_ref_auto.yaml
