"""Design tools of the seeds.

- :mod:`~hybridsim.synth.gain_schedule`: gain schedules for requested
  closed-loop roots by equating characteristic-equation coefficients at every
  table point (Lockheed §4.3), written as DAC coefficient tables;
- :mod:`~hybridsim.synth.output_feedback`: LQ optimal output feedback by
  steepest descent with Armijo steps (DLR Eqs. 26-46);
- :mod:`~hybridsim.synth.weights`: weights from maximum deviations (Wang & Surgenor);
- :mod:`~hybridsim.synth.weight_grid`: the grid over weights scored by a
  positioning run (DLR Section 5, Eq. 56);
- :mod:`~hybridsim.synth.phase_plane`: reaction-jet switching curves, dead band,
  hysteresis, digitised lines and time-delay compensation (Lockheed §4.2, §6.2).
"""
from .gain_schedule import (AxisTables, GainSchedule, characteristic_polynomial,
                            lateral_candidates, lateral_gain_matrix, lateral_matrices,
                            lateral_requested_roots, longitudinal_matrices, match_eigenvalues,
                            schedule_document, short_period_roots, synthesize_lateral,
                            synthesize_longitudinal, synthesize_schedule, write_schedule)
from .output_feedback import (ArmijoSettings, OutputFeedbackPlant, OutputFeedbackResult, evaluate,
                              lqr_gain, optimise_output_feedback)
from .phase_plane import (PhasePlaneDesign, PhasePlaneRun, dfg_breakpoints, minimum_time,
                          patch_settings, simulate, straight_line_slope)
from .weight_grid import (ScoreRun, WeightElement, WeightGridResult, absolute_error_criterion,
                          simulate_closed_loop, weight_grid)
from .weights import diagonal_weights, wang_surgenor_weights, weight_range

__all__ = [
    "AxisTables", "GainSchedule", "characteristic_polynomial", "lateral_candidates",
    "lateral_gain_matrix", "lateral_matrices", "lateral_requested_roots", "longitudinal_matrices",
    "match_eigenvalues", "schedule_document", "short_period_roots", "synthesize_lateral",
    "synthesize_longitudinal", "synthesize_schedule", "write_schedule",
    "ArmijoSettings", "OutputFeedbackPlant", "OutputFeedbackResult", "evaluate", "lqr_gain",
    "optimise_output_feedback",
    "PhasePlaneDesign", "PhasePlaneRun", "dfg_breakpoints", "minimum_time", "patch_settings",
    "simulate", "straight_line_slope",
    "ScoreRun", "WeightElement", "WeightGridResult", "absolute_error_criterion",
    "simulate_closed_loop", "weight_grid",
    "diagonal_weights", "wang_surgenor_weights", "weight_range",
]
