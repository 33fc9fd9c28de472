patchboard: linear delay-differential equation
description: |
  x'(t) = -x(t - 1), x = 1 for t <= 0 (scaled x/2: 0.5 MU).  The closed form, by the
  method of steps, is x(t) = sum_{n=0}^{floor(t)+1} (-(t - n + 1))^n / n!.
  The delay reads the integrator's output at every Runge-Kutta stage (cubic Hermite
  with the stored derivative), so the run keeps the integrator's fourth order.
components:
  - {id: x, type: integrator, ic: 0.5, inputs: [xd]}
  - {id: xd, type: delay, input: x, time: 1.0, initial: 0.5, note: "x(t - 1)"}
