runtape: 1
name: Mathieu equation
description: x'' + (a - 2q cos 2t) x = 0, a = 2, q = 0.5; c(t) fed through a DAC every 0.05 s.
patchboard: ../patchboards/mathieu.yaml
dacs:
  cx: {csv: mathieu_coef.csv, column: c, scale: 0.1}
run: {length: 20.0, step: 0.001, method: rk4, interrupt: 0.05, record: [x, v, cx], record_every: 10}
output: ../out/mathieu
