"""The hybrid optimiser (seed 000 Section 2): performance index of any form, grid then
gradient search by fast-time batch runs, minimax over adverse conditions, and
piecewise-linear gain schedules with look-ahead."""
from .evaluate import CandidateEvaluator
from .index import PerformanceIndex
from .schedule import ScheduleOptimizer, ScheduleResult
from .search import GradientResult, GridResult, gradient_search, grid_search
from .spec import OptimizeSpec, load_spec

__all__ = ["CandidateEvaluator", "PerformanceIndex", "ScheduleOptimizer", "ScheduleResult",
           "GradientResult", "GridResult", "gradient_search", "grid_search", "OptimizeSpec", "load_spec"]
