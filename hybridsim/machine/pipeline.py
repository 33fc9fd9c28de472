"""A lean numba compiler pipeline for the generated straight-line kernels.

numba's default nopython pipeline runs, before typing, passes that the generated kernel
source never needs — closure inlining, literal unrolling, dead-branch pruning, semantic
constant rewrites, literal propagation — and the SSA reconstruction, whose cost grows with
(variables assigned more than once) × (statements): in the fused loop (every state, stage
state and sampled memory slot reassigned in a loop with many branches, a written-out delay
line adding a dozen branches per evaluation) it was a third of the front end's time on the
reentry study tape.  Typing without SSA unifies the types of a variable's assignments; the
generated source gives every local one type (a float, an int or a bool), so the typed IR,
and so the machine code's floating-point operations, are the same.

:class:`KernelCompiler` keeps only what that source needs: bytecode to IR, its clean-up, type
inference, the legality checks and the lowering — the same lowering as the default pipeline,
so traces are bit for bit those of a kernel compiled with it (``tests/test_stage_loop.py``).
It is used with ``@njit(pipeline_class=KernelCompiler)`` by the generated modules only.
"""
from __future__ import annotations

from numba.core.compiler import CompilerBase
from numba.core.compiler_machinery import PassManager
from numba.core.typed_passes import (AnnotateTypes, IRLegalization, NativeLowering,
                                     NoPythonBackend, NopythonTypeInference)
from numba.core.untyped_passes import (FixupArgs, GenericRewrites, IRProcessing,
                                       TranslateByteCode)


class KernelCompiler(CompilerBase):
    """numba's nopython pipeline without the passes generated kernels never need (above)."""

    def define_pipelines(self):
        self.state.flags.enable_ssa = False
        pm = PassManager("hybridsim kernel")
        pm.add_pass(TranslateByteCode, "analyzing bytecode")
        pm.add_pass(FixupArgs, "fix up args")
        pm.add_pass(IRProcessing, "processing IR")
        pm.add_pass(GenericRewrites, "nopython rewrites")      # constant indices: static_getitem
        pm.add_pass(NopythonTypeInference, "nopython frontend")
        pm.add_pass(AnnotateTypes, "annotate types")
        pm.add_pass(IRLegalization, "ensure IR is legal prior to lowering")
        pm.add_pass(NativeLowering, "native lowering")
        pm.add_pass(NoPythonBackend, "nopython mode backend")
        pm.finalize()
        return [pm]
