kind: trim
name: mated ascent trim along the zero-lift trajectory (seed 000 Fig. 3.3-3)
description: |
  The trim angle of attack alpha0(t) and trim gimbal angle dg0(t) of the stand-in mated
  vehicle, from the simultaneous solution of the two trim equations at every second of the
  stand-in trajectory (trajectory.csv).  Zero lift: the normal-force coefficient vanishes
  (the orbiter's zero-alpha normal force is cancelled by a small negative alpha0).  Pitching
  moment about the mated c.g. (nose up +): alpha0's normal force at the c.p., the orbiter's
  zero-alpha normal force at its c.p., the gimballed thrust and the thrust-line offset eT.
tables: {csv: trajectory.csv, time_column: t}
constants:
  S: 600.0          # m², reference area (make_data.py, chosen)
  CN0o: 0.012       # orbiter normal-force coefficient at zero alpha, ref S (chosen)
  xcpo: -2.0        # m, orbiter c.p. relative to the orbiter c.g. (chosen)
unknowns: {alpha0: 0.0, dg0: 0.0}
equations:
  lift: "CN0o + CNa*alpha0"
  moment: "qbar*S*CNa*xcp*alpha0 + qbar*S*CN0o*(lo + xcpo) + Tc*lc*dg0 + T*eT"
tolerance: 1.0e-10
output:
  csv: trim.csv
  source: |
    Stand-in data (not the seed's MDAC-20 trim of Fig. 3.3-3): inputs from trajectory.csv
    (make_data.py), constants chosen, plausible for a vehicle of this class.
    alpha0 [rad] trim angle of attack; dg0 [rad] trim gimbal angle (seed "delta_theta0").
