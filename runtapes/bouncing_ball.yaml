runtape: 1
name: bouncing ball
description: dropped from 1 m onto a stiff damped floor; comparator + switch + limiter.
patchboard: ../patchboards/bouncing_ball.yaml
run: {length: 5.0, step: 0.0005, method: rk4, interrupt: 0.1, record: [ym, vm, floor], record_every: 4}
output: ../out/bouncing_ball
