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
inference (each builtin call's signature resolved once: :class:`MemoTypeInference`), the
legality checks and the lowering — the same lowering as the default pipeline,
so traces are bit for bit those of a kernel compiled with it (``tests/test_lean_pipeline.py``).
It is used with ``@njit(pipeline_class=KernelCompiler)`` by the generated modules only.
"""
from __future__ import annotations

import operator

from numba.core import types
from numba.core.compiler import CompilerBase
from numba.core.compiler_machinery import PassManager, register_pass
from numba.core.typed_passes import (AnnotateTypes, IRLegalization, NativeLowering,
                                     NoPythonBackend, NopythonTypeInference)
from numba.core.untyped_passes import (FixupArgs, GenericRewrites, IRProcessing,
                                       TranslateByteCode)


#: Indexing, typed by the operator itself (not a ``types.Function``): every ``v[12] = s12``
_INDEXING = (operator.getitem, operator.setitem)


@register_pass(mutates_CFG=True, analysis_only=False)
class MemoTypeInference(NopythonTypeInference):
    """numba's type inference, with each builtin call's typing (an operator, indexing — also
    by a literal index, ``static_getitem`` — or a function such as ``abs`` on given argument
    types) resolved once per compile.

    numba resolves the signature of every call site — every ``a * b`` — by trying each of
    the operator's templates in turn (numpy's ufunc loops among them) on every propagation
    round: 6 ms a call site under load, a third of the reentry tape's compile.  A builtin's
    signature is a function of its argument types, so the first resolution is the answer
    for every later one with the same types (the same signature object: the lowering picks
    the same implementation).  Calls of compiled functions and failed resolutions are left
    to numba."""

    _name = "hybridsim_memo_type_inference"

    def run_pass(self, state):
        ctx = state.typingctx
        before = ctx.__dict__.get("resolve_function_type")   # an enclosing compile's memo
        resolve = before or ctx.resolve_function_type
        memo: dict = {}

        def memo_resolve(func, args, kws):
            if not (isinstance(func, (types.Function, str)) or func in _INDEXING):
                return resolve(func, args, kws)
            try:
                key = (func, tuple(args), tuple(sorted(kws.items())) if kws else ())
                sig = memo.get(key)
            except TypeError:            # an unhashable argument type: as numba does
                return resolve(func, args, kws)
            if sig is None:
                sig = resolve(func, args, kws)
                if sig is not None:
                    memo[key] = sig
            return sig

        ctx.resolve_function_type = memo_resolve
        try:
            return super().run_pass(state)
        finally:
            if before is None:
                del ctx.resolve_function_type
            else:
                ctx.resolve_function_type = before


class KernelCompiler(CompilerBase):
    """numba's nopython pipeline without the passes generated kernels never need (above)."""

    def define_pipelines(self):
        self.state.flags.enable_ssa = False
        pm = PassManager("hybridsim kernel")
        pm.add_pass(TranslateByteCode, "analyzing bytecode")
        pm.add_pass(FixupArgs, "fix up args")
        pm.add_pass(IRProcessing, "processing IR")
        pm.add_pass(GenericRewrites, "nopython rewrites")      # constant indices: static_getitem
        pm.add_pass(MemoTypeInference, "nopython frontend")
        pm.add_pass(AnnotateTypes, "annotate types")
        pm.add_pass(IRLegalization, "ensure IR is legal prior to lowering")
        pm.add_pass(NativeLowering, "native lowering")
        pm.add_pass(NoPythonBackend, "nopython mode backend")
        pm.finalize()
        return [pm]
