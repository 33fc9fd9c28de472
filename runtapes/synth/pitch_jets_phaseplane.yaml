# Phase-plane design of reaction-jet (APS) switching for one axis (seed 000
# §4.2, Figs. 4.2-1 to 4.2-5; §6.2: 10 deg attitude error, 0.14 s valve delay).
#   hybridsim synth phaseplane runtapes/synth/pitch_jets_phaseplane.yaml
# Rigid body I theta'' = L (Eq. 4.2-18), single torque level; the runs are:
# no delay, delay without compensation (limit cycle), delay compensated.
kind: phase_plane
title: pitch jets, 10 deg error, 0.14 s delay
inertia: 1.41e7            # slug ft^2 (the seed's hypothetical vehicle, pitch)
torques: [70500.0]         # ft lb per level  ->  a = L/I = 0.005 rad/s^2
dead_band: 0.0087          # rad, E_d = 0.5 deg (half width, on the switching function)
hysteresis: 0.0017         # rad, E_h = 0.1 deg
rate_dead_band: 0.0001     # rad/s: rates below this are not nulled inside the dead band
delay: 0.14                # s, fuel valves etc. as a pure delay (seed §6.2)
compensate: true           # logic on the state predicted one delay ahead
switching: parabola        # or 'line': the straight-line approximation of Fig. 4.2-2b
initial: {error: 0.17453, rate: 0.0}     # 10 deg
run: {t_end: 90.0, dt: 0.01}
scaling: {error_max: 0.2, rate_max: 0.05, dfg_segments: 8}   # machine-unit maxima of e1, e2
output:
  settings: out/pitch_jets_phaseplane.json
  plot: out/pitch_jets_phaseplane.png
