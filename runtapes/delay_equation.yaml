runtape: 1
name: linear delay equation x'(t) = -x(t - 1)
description: |
  Method-of-steps closed form; x(3) = 1 - 3 + 2 - 1/6 ... see the patchboard.  Stand-in
  problem (a textbook delay equation), in machine units.
patchboard: ../patchboards/delay_equation.yaml
run: {length: 10.0, step: 0.01, method: rk4, interrupt: 0.5, record: [x, xd], record_every: 10}
output: ../out/delay_equation
