problem: 1
name: mated ascent load relief by elevon blending (seed 000 §3, §6.1)
description: |
  Pitch-plane perturbation equations of a mated booster/orbiter about its zero-lift ascent
  trajectory (seed Eq. 3-1), TVC position + rate control a0 = 1.5, a1 = 0.5 s in parallel with
  the elevons through the blending ratio ke(t) (Fig. 3.2-1), trim dg0(t), alpha0(t) from
  'hybridsim synth trim-history' (Fig. 3.3-3), a synthetic headwind aw(t), and the booster/orbiter
  interface loads computed during the run and distributed by the [A] matrix (§3.3, Fig. 3.3-1).
  STAND-IN DATA: trajectory.csv, winds.csv, trim.csv and the constants below are not the
  seed's MDAC-20 / MSFC data (not in the OCR); each file and constant says where it came from.
patchboard: ../../patchboards/ascent/ascent.yaml
states:
  z: {unit: m, ic: 0.0, max: 4000.0}          # drift normal to the nominal path (z down)
  w: {unit: m/s, ic: 0.0, max: 100.0}         # its rate
  theta: {unit: rad, ic: 0.0, max: 0.05}      # pitch attitude perturbation (nose up +)
  q: {unit: rad/s, ic: 0.0, max: 0.05}        # pitch rate
  de: {unit: rad, ic: 0.0, max: 0.3}          # elevon deflection (trailing edge down +: lift up)
constants:
  S: 600.0          # m², reference area — chosen (make_data.py)
  CNde: 0.60        # elevon normal-force derivative, 1/rad, ref S — chosen
  fN: 0.70          # orbiter share of the mated normal-force slope — chosen
  fA: 0.30          # orbiter share of the axial force — chosen
  CN0o: 0.012       # orbiter normal-force coefficient at zero alpha — chosen (as in trim.yaml)
  xcpo: -2.0        # m, orbiter c.p. relative to the orbiter c.g. — chosen (as in trim.yaml)
  xeo: -14.0        # m, elevon station relative to the orbiter c.g. — chosen (make_data.py X_EO)
  mo: 3.2e5         # kg, orbiter mass — chosen
  Io: 1.8e8         # kg m², orbiter pitch inertia — chosen
  a0: 1.5           # TVC position gain — seed §6.1 (constant-gain controller a0 = 1.5)
  a1: 0.5           # s, TVC rate gain — seed §6.1 (a1 = 0.5 s)
  tau_e: 0.25       # s, elevon actuator lag H_e(s) = 1/(1 + tau_e s) — chosen (slower than the engines, §6.1)
  l1: 14.0          # m, forward attachment point 1 ahead of the orbiter c.g. — chosen (Fig. 3.3-1 geometry)
  l4: 11.0          # m, aft attachment points 2, 3, 4 behind the orbiter c.g. — chosen
  hh: 0.5           # m, attachment plane below the orbiter c.g. — chosen
coefficients:
  m: {csv: trajectory.csv, column: m}
  I: {csv: trajectory.csv, column: I}
  T: {csv: trajectory.csv, column: T}
  Tc: {csv: trajectory.csv, column: Tc}
  qbar: {csv: trajectory.csv, column: qbar}
  V: {csv: trajectory.csv, column: V}
  CNa: {csv: trajectory.csv, column: CNa}
  CA: {csv: trajectory.csv, column: CA}
  lc: {csv: trajectory.csv, column: lc}
  xcp: {csv: trajectory.csv, column: xcp}
  lo: {csv: trajectory.csv, column: lo}
  xe: {csv: trajectory.csv, column: xe}
  alpha0: {csv: trim.csv, column: alpha0}
  dg0: {csv: trim.csv, column: dg0}
  aw: {csv: winds.csv, column: aw_A}                 # wind A; the optimiser's second condition swaps in aw_B
  ke: {time: [0.0, 110.0], values: [0.0, 0.0]}      # blending ratio: baseline ke = 0 (seed §6.1)
  # data reduction: the k coefficients of Eq. 3-1 and the load coefficients, from the tables
  invV: "1/max(V, 100)"            # 1/V, floored at 100 m/s (first ~20 s, where w ≈ 0) — chosen
  kth: "(T - qbar*S*CA)/m"
  ka: "qbar*S*CNa/m"
  kxc: "Tc/m"
  kxe: "qbar*S*CNde/m"
  kma: "qbar*S*CNa*xcp/I"
  kmc: "Tc*lc/I"
  kme: "qbar*S*CNde*xe/I"
  Nao: "fN*qbar*S*CNa"
  Ne: "qbar*S*CNde"
  molo: "mo*lo"
  Naoxc: "fN*qbar*S*CNa*xcpo"
  Nexe: "qbar*S*CNde*xeo"
  FX1: "mo*(T - qbar*S*CA)/m + fA*qbar*S*CA"
  FZ1n: "mo*(Tc*dg0 - T*alpha0)/m + qbar*S*CN0o + fN*qbar*S*CNa*alpha0"
  MY1n: "-xcpo*(qbar*S*CN0o + fN*qbar*S*CNa*alpha0)"
define:
  alpha: "theta + w*invV + aw"
  dg: "-(a0*theta + a1*q)"
  dgT: "dg0 + dg"
  wdot: "-kth*theta - ka*alpha + kxc*dg - kxe*de"
  qdot: "kma*alpha + kmc*dg + kme*de"
  FZ1: "FZ1n + mo*(wdot - lo*qdot) + Nao*alpha + Ne*de"
  MY1: "MY1n + Io*qdot - Naoxc*alpha - Nexe*de"
  # rows of [A] (seed Fig. 3.3-1) for the pitch plane, F_y1 = M_x1 = M_z1 = 0 (so R1y = R4y = 0):
  # points 1 (l1 ahead), 2, 3 (l4 behind, ±half-track), 4 (l4 behind), all hh below the orbiter c.g.
  R1x: "FX1"
  R1z: "(l4*FZ1 - MY1 + hh*FX1)/(l1 + l4)"
  R2z: "(l1*FZ1 + MY1 - hh*FX1)/(2*(l1 + l4))"
  R3z: "(l1*FZ1 + MY1 - hh*FX1)/(2*(l1 + l4))"
  Rr: "sqrt((R2z + R3z)**2)"
equations:
  z: "w"
  w: "wdot"
  theta: "q"
  q: "qdot"
  de: "(ke*dg - de)/tau_e"
time_scale: 1000
run: {length: 100.0, step: 0.01, interrupt: 0.5, method: rk4, record_every: 10,
      record: [nzi, wi, th, qi, dei, dgt, nal, fz1, my1, r1z, r2z, r3z, rr, ked, awd]}
scaling: {margin: 1.3, pot_tolerance: 0.01}
static_check: {ics: test, tolerance: 0.001}
dynamic_check: {tolerance: 0.2, coefficients: stairstep, variables: [nzi, wi, th, qi, dei, rr]}
reference: {method: DOP853, rtol: 1.0e-9}     # the digital simulation (scipy): ample for a 0.2 % FS check
pace: {mode: paced, time_scale: 1000, drop_factor: 2, min_time_scale: 1}
optimize:
  # seed §6.1: the elevon blending ratio ke(t) as a polygon, update interval Δt = 5 s, look-ahead
  # T = 15 s (the seed: 15–20 s), minimax over the two synthetic headwinds, from the constant-gain
  # baseline a0 = 1.5, a1 = 0.5 s, ke = 0.  ke in its own units (units: coefficient; the DAC's scale to MU).
  schedules:
    - {dac: ked, units: coefficient, initial: 0.0, slope_low: -0.4, slope_high: 0.4, grid: 5, low: 0.0, high: 4.0}
  update: 5.0
  lookahead: 15.0
  conditions:
    - {name: wind A}
    - {name: wind B, dacs: {awd: {csv: winds.csv, column: aw_B}}}
  # J = J' + q J'' in kg of payload, over recorded signals in MU (scales fixed in the patch:
  # rr 2.5e6 N, dgt 0.2 rad, nzi 4000 m, wi 100 m/s, qi 0.05 rad/s)
  index:
    # aft interface load: 0.00208 kg/N (seed §3.3.1) beyond the design load 4e5 N (seed §6.1)
    - {peak: "0.00208*max(rr*2.5e6 - 4.0e5, 0)"}
    # total gimbal angle beyond 7° (seed §6.1); 100 kg/deg chosen (the seed's value is lost in the OCR)
    - {peak: "100*max(abs(dgt)*0.2*57.29578 - 7, 0)"}
    # trajectory deviations at the end of the window (at t = 100 s on the whole run): |∂P/∂x| = 0.061
    # kg/m, |∂P/∂ẋ| = 6.8 kg/(m/s) (seed §3.3.3), charged by magnitude
    - {final: "0.061*abs(nzi*4000) + 6.8*abs(wi*100)"}
    # rate criterion J'' = ∫ (θ̇/θ̇_ME)² dt, θ̇_ME = 1°/s, weight q = 20 kg/s — chosen (seed §3.3, §6.1)
    - {integral: "(qi*0.05/0.0174533)**2", weight: 20.0}
  gradient: {max_iter: 3, tol: 1.0e-6, step: 1.0e-2}
output: ../../out/ascent
tape: built/ascent.yaml
