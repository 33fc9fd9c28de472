runtape: 1
name: bouncing ball with restitution, on the patchboard
description: |
  Comparator -> integrator load (-e·v) at each impact, located inside the step.
  First impacts at 0.4515, 1.1739, 1.7518, 2.2142 s (closed form, see the patchboard).
patchboard: ../patchboards/bouncing_ball_logic.yaml
run: {length: 4.0, step: 0.001, method: rk4, interrupt: 0.1, record: [ym, vm, impact], record_every: 5}
output: ../out/bouncing_ball_logic
