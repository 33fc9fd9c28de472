runtape: 1
name: Mathieu equation (function source)
description: x'' + (a - 2q cos 2t) x = 0, a = 2, q = 0.5; c(t) from a function source at every stage.
patchboard: ../patchboards/mathieu_function.yaml
run: {length: 20.0, step: 0.01, method: rk4, interrupt: 0.5, record: [x, v, c], record_every: 5}
output: ../out/mathieu_function
