runtape: 1
name: Mathieu equation (linear-hold DAC)
description: x'' + (a - 2q cos 2t) x = 0; c(t) through a DAC every 0.05 s that ramps to each next row.
patchboard: ../patchboards/mathieu_ramp.yaml
dacs:
  cx: {csv: mathieu_coef.csv, column: c, scale: 0.1}
run: {length: 20.0, step: 0.001, method: rk4, interrupt: 0.05, record: [x, v, cx], record_every: 10}
output: ../out/mathieu_ramp
