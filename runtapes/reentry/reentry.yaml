# The reentry study of seed 000 (§4, §6.2) as a problem: three-axis small-perturbation
# equations of a delta-wing reusable booster from separation to 395 s, with the
# preprocessor's coefficient tables K1..K25 (hybridsim preprocess vehicle.yaml), the
# synthesised aero gain schedules (hybridsim synth gains gains.yaml), first-order surface
# actuators with rate and position limits, APS reaction jets as relays with dead band and
# hysteresis on straight attitude-error-and-rate switching lines (Fig. 4.2-2b), the 0.14 s
# valve delay, and the seed's run schedule (commands.csv: elevons throughout, rudder and
# aileron on at 220 s, APS off at 240 s, alternating 1 deg pitch and bank pulses).
# STAND-IN vehicle data (vehicle.yaml), not the seed's GDC/B-9U booster.
# Angles in degrees, rates in deg/s (the seed's engineering units, §6.2).
# The blending logic of the three axes (Eq. 4.2-24, Fig. 4.2-7) is selected by the constants
# 'blend' and 'mixed' below (per axis: blend_e, blend_a, blend_r): blend = 0 is the seed's §6.2
# strategy (the optimisation's).
#   hybridsim tape build runtapes/reentry/reentry.yaml     # -> runtapes/reentry/built/reentry.yaml
#   hybridsim tape build runtapes/reentry/reentry.yaml --set blend=1 --set mixed=1 -o ...   # mixed logic
#   ... --set blend=1 --set blend_r=0 -o ...      # blending in pitch and roll, yaw as in §6.2
# A command that drives every surface past its limit: reentry_saturating.yaml.
# The patch is generated from these equations (patch: auto); the hand-wired patch of the same
# problem is kept for comparison:
#   hybridsim tape build runtapes/reentry/reentry.yaml --patch patchboards/reentry/reentry.yaml \
#       -o runtapes/reentry/built/reentry_hand.yaml
problem: 1
name: booster reentry, three axes, APS + aero (seed 000 §6.2)
description: >-
  Alternating 1 deg pitch and bank command pulses, 10 s wide, every 20 s; elevons on
  throughout, rudder and aileron on at 220 s, APS off at 240 s; jets through a 0.14 s
  valve delay.  Stand-in data (vehicle.yaml).
patch: auto
patchboard: ../../patchboards/reentry/reentry_auto.yaml
# signals the optimiser's index reads by name (ea, ephi, wy, wx, wz) at + sign; the blending
# selectors keep their pots whatever their value, so a change of logic changes data, not wiring
# and the surface rates dedot, drdot (the hydraulic-weight term J_hyd reads them);
autopatch: {positive: [ea, ephi, wy, wx, wz, dedot, drdot], adjustable: [blend, blend_e, blend_a, blend_r, single_e, single_a, single_r]}
states:
  a:   {unit: deg,   ic: 0.0, max: 3.0, label: "angle of attack perturbation"}
  q:   {unit: deg/s, ic: 0.0, max: 3.0, label: "pitch rate"}
  b:   {unit: deg,   ic: 0.0, max: 3.0, label: "sideslip"}
  p:   {unit: deg/s, ic: 0.0, max: 5.0, label: "roll rate"}
  r:   {unit: deg/s, ic: 0.0, max: 3.0, label: "yaw rate"}
  phi: {unit: deg,   ic: 0.0, max: 5.0, label: "bank angle perturbation"}
  psi: {unit: deg,   ic: 0.0, max: 5.0, label: "heading perturbation"}
  de:  {unit: deg,   ic: 0.0, max: 25.0, label: "elevon"}
  da:  {unit: deg,   ic: 0.0, max: 20.0, label: "aileron"}
  dr:  {unit: deg,   ic: 0.0, max: 20.0, label: "rudder"}
  # APS propellant weight used per axis (seed 6.2: W = integral of |M|/(l*Isp) dt)
  wy:  {unit: N,     ic: 0.0, max: 1000.0, label: "pitch APS propellant"}
  wx:  {unit: N,     ic: 0.0, max: 1000.0, label: "roll APS propellant"}
  wz:  {unit: N,     ic: 0.0, max: 1000.0, label: "yaw APS propellant"}
constants:
  # surfaces (vehicle.yaml 'surfaces': chosen)
  tau_e: 0.1
  rate_e: 20.0
  dmax_e: 20.0
  tau_a: 0.1
  rate_a: 20.0
  dmax_a: 15.0
  tau_r: 0.1
  rate_r: 20.0
  dmax_r: 15.0
  # jet accelerations per firing axis [deg/s^2] = K6, K22..K25 of coefficients.csv (constant:
  # mass and inertias do not vary, seed §4.1 assumption 1)
  K6: 0.304765
  K22: 0.34309
  K23: 0.00515924
  K24: 0.0322453
  K25: 0.323581
  # APS propellant flow while a jet fires [N/s of propellant weight] = thrust/Isp (vehicle.yaml
  # 'jets': 3000 N pitch and yaw, 2000 N roll, Isp 290 s; chosen); |M|/(l*Isp) = F/Isp
  wfy: 10.344828
  wfx: 6.896552
  wfz: 10.344828
  # APS switching lines E = kp*(attitude error) + kr*rate (Eqs. 4.2-1 to 4.2-3), relays with
  # dead band dbj and hysteresis hj on E [deg] (Fig. 4.2-1).  Starting (non-optimised) gains:
  # kp = 1 and kr = the straight-line slope 3*rate_max/(8a) of Fig. 4.2-2b with
  # rate_max = 2 deg/s (synth phaseplane, switching: line) - chosen.
  kpy: 1.0
  kry: 2.46
  kpx: 1.0
  krx: 2.19
  kpz: 1.0
  krz: 2.32
  dbj: 0.3
  hj: 0.06
  # Blending logic of the three axes (Eq. 4.2-24, Fig. 4.2-7), selected by data (pots and DAC
  # tables, the same wiring: a change does not recompile the kernel):
  #   blend = 0: the §6.2 strategy - the surfaces always (elevons throughout, aileron and
  #              rudder from 220 s), the jets on their switching lines (until 240 s); the
  #              optimisation's setting
  #   blend = 1, mixed = 0: single-control-system logic - a surface while its command is within
  #              the surface limit; beyond it that axis's jets alone (the surface command cut off)
  #   blend = 1, mixed = 1: mixed logic - the surface always (held at its limit) and the jets
  #              for the part of the command beyond the limit
  # In roll and yaw the logic acts once the aileron and rudder are on (lat_on, 220 s): before,
  # the lateral jets are the only control and stay on their switching lines.  The surface cut
  # of the single logic acts only while the APS is on (aps_on): without jets a saturated
  # surface stays at its limit.  blend_e, blend_a, blend_r select per axis (pitch, roll, yaw);
  # by default all follow 'blend'.
  # The limit detectors: |surface command| > its limit, off again below the limit - hb (hb chosen).
  blend: 0.0
  mixed: 0.0
  blend_e: "blend"
  blend_a: "blend"
  blend_r: "blend"
  hb: 1.0
  single_e: "blend_e*(1 - mixed)"
  single_a: "blend_a*(1 - mixed)"
  single_r: "blend_r*(1 - mixed)"
  # (no delay compensation on this tape: the jets fire through the 0.14 s valve delay as
  # they are; compensation is studied with 'synth phaseplane', phaseplane_10deg.yaml)
coefficients:
  K1: {csv: coefficients.csv, column: K1, time_column: t}
  K2: {csv: coefficients.csv, column: K2, time_column: t}
  K3: {csv: coefficients.csv, column: K3, time_column: t}
  K4: {csv: coefficients.csv, column: K4, time_column: t}
  K5: {csv: coefficients.csv, column: K5, time_column: t}
  K7: {csv: coefficients.csv, column: K7, time_column: t}
  K8: {csv: coefficients.csv, column: K8, time_column: t}
  K9: {csv: coefficients.csv, column: K9, time_column: t}
  K10: {csv: coefficients.csv, column: K10, time_column: t}
  K11: {csv: coefficients.csv, column: K11, time_column: t}
  K12: {csv: coefficients.csv, column: K12, time_column: t}
  K13: {csv: coefficients.csv, column: K13, time_column: t}
  K14: {csv: coefficients.csv, column: K14, time_column: t}
  K15: {csv: coefficients.csv, column: K15, time_column: t}
  K16: {csv: coefficients.csv, column: K16, time_column: t}
  K17: {csv: coefficients.csv, column: K17, time_column: t}
  K18: {csv: coefficients.csv, column: K18, time_column: t}
  K19: {csv: coefficients.csv, column: K19, time_column: t}
  K20: {csv: coefficients.csv, column: K20, time_column: t}
  K21: {csv: coefficients.csv, column: K21, time_column: t}
  K_alpha: {csv: aero_gains.csv, column: K_alpha, time_column: t}
  K_q: {csv: aero_gains.csv, column: K_q, time_column: t}
  K_beta_a: {csv: aero_gains.csv, column: K_beta_a, time_column: t}
  K_p_a: {csv: aero_gains.csv, column: K_p_a, time_column: t}
  K_phi_a: {csv: aero_gains.csv, column: K_phi_a, time_column: t}
  K_r_r: {csv: aero_gains.csv, column: K_r_r, time_column: t}
  alpha_c: {csv: commands.csv, column: alpha_c, time_column: t}
  phi_c: {csv: commands.csv, column: phi_c, time_column: t}
  lat_on: {csv: commands.csv, column: lat_on, time_column: t}
  aps_on: {csv: commands.csv, column: aps_on, time_column: t}
  KBA: "K_beta_a*lat_on"
  KPA: "K_p_a*lat_on"
  KPHA: "K_phi_a*lat_on"
  KRR: "K_r_r*lat_on"
define:
  # attitude errors [deg] and the APS switching lines E = kp*(attitude - command) + kr*rate
  # (Eqs. 4.2-1 to 4.2-3, Fig. 4.2-2b), named signals at given full scales
  ea:   {expr: "alpha_c - a", max: 3.0}
  ephi: {expr: "phi_c - phi", max: 5.0}
  ey:   {expr: "kry*q - kpy*ea", max: 10.0}
  ex:   {expr: "krx*p - kpx*ephi", max: 10.0}
  ez:   {expr: "kpz*psi + krz*r", max: 10.0}
  # surface commands, not yet limited: elevon (Eq. 4.2-4), aileron and rudder (Eqs. 4.2-5,
  # 4.2-6, here with the opposite sign: the aileron command is -dan, the rudder's -dnr), and
  # the limit detectors of the blending logic (1 while the command is beyond the limit)
  dec:  "K_alpha*ea - K_q*q"
  sat:  "relay(dec, dmax_e, hb, 1)**2"
  dan:  "KBA*b + KPA*p - KPHA*(phi_c - phi)"
  sata: "relay(dan, dmax_a, hb, 1)**2"
  dnr:  "KRR*r"
  satr: "relay(dnr, dmax_r, hb, 1)**2"
  # relay inputs: the switching lines gated by the APS schedule and by the blending logic
  # (blend = 0: on throughout, as in §6.2); at the lines' own full scale
  uy:   {expr: "-aps_on*ey*(1 - blend_e + blend_e*sat)", max: 10.0}
  ux:   {expr: "-aps_on*ex*(1 - blend_a*lat_on + blend_a*lat_on*sata)", max: 10.0}
  uz:   {expr: "-aps_on*ez*(1 - blend_r*lat_on + blend_r*lat_on*satr)", max: 10.0}
  # surface rates [deg/s] (Eqs. 4.2-7 to 4.2-9: first-order actuators, rate-limited), named at
  # the full scales the patch gives them so that J_hyd (seed 4.4.3-4.4.4; runtapes/reentry/
  # study.py) reads them on this tape; the elevon command limited at dmax_e and, in
  # single-control-system logic, cut off while it exceeds the limit and the APS is on (the jets
  # then act alone); the same for aileron and rudder
  dedot: {expr: "limit((limit(dec, -dmax_e, dmax_e)*(1 - single_e*aps_on*sat) - de)/tau_e, -rate_e, rate_e)", max: 25.0}
  dadot: "limit((-limit(dan, -dmax_a, dmax_a)*(1 - single_a*aps_on*sata) - da)/tau_a, -rate_a, rate_a)"
  drdot: {expr: "limit((-limit(dnr, -dmax_r, dmax_r)*(1 - single_r*aps_on*satr) - dr)/tau_r, -rate_r, rate_r)", max: 50.0}
  # jet commands (-1, 0, +1) through the 0.14 s valve delay
  jy:   "delay(relay(uy, dbj, hj, 1), 0.14)"
  jx:   "delay(relay(ux, dbj, hj, 1), 0.14)"
  jz:   "delay(relay(uz, dbj, hj, 1), 0.14)"
equations:
  a:   "K1*a + q + K2*de"
  q:   "K3*a + K4*q + K5*de + K6*jy"
  b:   "K7*b + K8*p + K9*r + K10*phi + K11*dr"
  p:   "K12*b + K13*p + K14*r + K15*da + K16*dr + K22*jx + K24*jz"
  r:   "K17*b + K18*p + K19*r + K20*da + K21*dr + K23*jx + K25*jz"
  phi: "p"
  psi: "r"
  # the surfaces: their rates (define above)
  de:  "dedot"
  da:  "dadot"
  dr:  "drdot"
  # propellant: |jet| = jet*jet for a three-level jet command (0 or +-1)
  wy:  "wfy*jy*jy"
  wx:  "wfx*jx*jx"
  wz:  "wfz*jz*jz"
time_scale: 1000
# kernel: straight-line (the table-driven kernel is ~4x slower on this 100-element patch)
run: {length: 395.0, step: 0.001, interrupt: 1.0, method: rk4, record_every: 100, kernel: straight}
scaling: {margin: 1.2, pot_tolerance: 0.02}
static_check: {ics: {a: 0.5, q: -0.1, b: 0.4, p: -0.1, r: 0.05, phi: 0.2, psi: -0.1, de: 2.0, da: -1.5, dr: 1.0}, tolerance: 0.001}
# Dynamic check: 0-50 s, every jet fires (pitch, roll and yaw pulses from 38 s on), compared
# as a plot match (seed 000 5.4) with a time tolerance: the machine must lie in the tube of the
# digital simulation - its [min, max] over t -/+ 0.2 s, widened by 0.5 % FS - and every jet relay
# must switch as often as in the digital simulation, each switching within 0.2 s of its twin.
# Why 0.2 s: the machine's states differ from the digital simulation's by a few 1e-4 MU (pots
# dialled to 1e-4, 16-bit DACs, the 1 ms RK4 step against DOP853), and a switching function E
# crossing its dead-band edge at dE/dt moves the firing by dE/(dE/dt).  On a clean crossing
# (dE/dt 0.1-1 MU/s) that is under 3 ms, the 1 ms step's quantum; where E grazes the edge it is
# large: the yaw line at 53.6 s (dE_z/dt = 0.0024 MU/s) fires 3e-4/0.0024 = 0.125 s early, and at
# the optimum the roll line creeps to 0.2993 deg (digital) / 0.3012 deg (machine) against the
# 0.3 deg edge and fires 0.093 s early - the shifted pulse (K22 = 0.34 deg/s^2) is 0.62 % FS of p
# pointwise although the plots lie on each other.  0.2 s admits 3e-4 MU at dE/dt down to
# 0.0015 MU/s; it is of the 0.14 s valve delay's size (a lag the vehicle lives with anyway),
# 200 steps, a fifth of the 1 s data interval.  A missing or extra firing, a shift beyond
# 0.2 s, or a value error of 0.5 % FS where the reference is flat still fails.
dynamic_check: {length: 50.0, tolerance: 0.5, time_tolerance: 0.2, coefficients: stairstep}   # the DACs deliver stairsteps
# paced at 1000x: 395 s of problem time in 0.395 s of wall time, a DAC update every 1 ms of wall
# time; realtime: SCHED_FIFO on one CPU where the system grants it (the run says when it does not)
pace: {mode: paced, realtime: true}
output: ../../out/reentry
tape: built/reentry.yaml
# The APS optimisation of seed 6.2 (hybridsim optimize built/reentry.yaml; the whole study with
# its beta = 100 / 1000 comparison and figures: python runtapes/reentry/study.py).  J in seconds:
#   J = J_error + J_fuel
#   J_error = integral over 0..395 s of (a1 e_alpha^2 + a2 e_phi^2) dt,  a1 = a2 = 1/e_ref^2 with
#             e_ref = 1 deg, the height of the command pulses: J_error is the time, in seconds,
#             that an error as large as the command would have to last to cost as much
#             (J_error/395 s = the mean-square error in command heights);
#   J_fuel  = b (W_pitch + W_roll + W_yaw),  b = T/W_budget = 395 s / 4413 N = 0.08951 s/N, with
#             W_budget = 1 % of the stand-in booster's weight (45 000 kg x g = 441 kN; chosen, a
#             plausible reentry APS attitude-control allowance): spending the whole allowance costs
#             as much as an error of the command's size throughout the flight.
# In the machine's terms (component ids, MU): ea = (alpha_c - a)/3 deg and ephi = (phi_c - phi)/5 deg
# per MU, so the weights 9 a1 and 25 a2; the propellant integrators wy, wx, wz carry 1000 N per MU
# (the scale the patch gives them), so the weight 1000 b = 89.51.  (The earlier b = 0.05 s/N on a
# 4 x 4 grid stayed at the start: its grid straddled the good region; b = 0.2 s/N switched the
# pitch jets off.)
#   (J_hyd, the hydraulic-weight term of seed 4.4.3-4.4.4 over 340..395 s, is scored beside J by
#   runtapes/reentry/study.py on the hand patch's surface-rate signals: the generated patch names
#   no surface rate, and the APS gains cannot move it - the APS is off from 240 s.)
# Parameters: the position and rate gains of the pitch, yaw and roll jets (pots of the switching
# lines E = kp*(error) + kr*rate), optimised pitch first, then yaw with pitch fixed, then roll
# (seed 6.2).  Engineering gains = pot x 10/3 (kpy, kry, krz), x 2 (kpx, kpz), x 20 (krx)
# (python runtapes/reentry/engineering_laws.py REPORT prints the laws in deg and deg/s).
optimize:
  parameters:
    - {pot: kpy, low: 0.03, high: 0.6, grid: 7}
    - {pot: kry, low: 0.05, high: 1.0, grid: 6}
    - {pot: kpz, low: 0.05, high: 1.0, grid: 6}
    - {pot: krz, low: 0.05, high: 1.0, grid: 6}
    - {pot: kpx, low: 0.05, high: 1.0, grid: 6}
    - {pot: krx, low: 0.02, high: 0.5, grid: 6}
  passes:
    - {name: pitch, parameters: [kpy, kry]}
    - {name: yaw, parameters: [kpz, krz]}
    - {name: roll, parameters: [kpx, krx]}
  index:
    - {integral: "ea**2", weight: 9.0}
    - {integral: "ephi**2", weight: 25.0}
    - {final: "wy", weight: 89.51}
    - {final: "wx", weight: 89.51}
    - {final: "wz", weight: 89.51}
  gradient: {max_iter: 6, tol: 1.0e-4, step: 2.0e-2}
