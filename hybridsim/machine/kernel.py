"""Compile, cache and call the analog kernel.

:func:`compile_kernel` turns a patch into a :class:`Kernel`: the generated
source is written once into the kernel cache directory (``$HYBRIDSIM_CACHE``,
default ``~/.cache/hybridsim/kernels``) under a name made from the wiring hash,
and numba caches the compiled machine code beside it, so a second process —
or the same patch with other pot/DAC values — does not recompile.

Kernel choice (``kind``): ``"straight"`` (generated straight-line code: one function, the
fused loop, up to :data:`CHUNK` components, or :data:`FUSED_UP_TO` without located elements;
chunks of :data:`CHUNK` above: :func:`fused_loop`), ``"table"`` (one compiled program for every patch,
driven by the patch's op tables: :mod:`hybridsim.machine.table`) or ``"auto"``
(straight-line up to :data:`TABLE_THRESHOLD` components, table-driven above) — all
bit-identical — and ``"fast"``: the straight-line kernel with each integrator's input folded
into one coefficient per source and fused multiply-adds (:func:`codegen.fold_derivatives`),
which rounds differently (traces agree to rounding, not bit for bit).  Folding is done in
the fused loop's plain step only: a patch with located elements, or a chunked one, gets the
same code under ``fast`` as under ``straight``.
"""
from __future__ import annotations

import hashlib
import importlib.util
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType

import numpy as np

from ..progress import stage
from .cache import cache_subdir, heal_call, interrupt_held, load_without_refresh, warn_damaged
from .codegen import located, straight_line_source
from .layout import Layout
from .patchboard import Patch
from .table import TABLE_LOCATE_SOURCE, TABLE_SOURCE, table_program

#: Above this many components ``auto`` picks the table-driven kernel: a new wiring then costs
#: no compile at all (the table kernel is compiled once for every patch), where the chunked
#: straight-line kernel of 1 000 components takes 10-15 s to compile cold (quiet machine, before
#: its chunks took pointers: 0.5-0.65x of that since), for a step cost 1.3-1.5 times
#: lower (benchmarks/GROWTH.md).
TABLE_THRESHOLD = 400
#: Straight-line code above the fused loop's size (:func:`fused_loop`) is emitted in functions
#: of this many components, stepped by the generic loop (one call per chunk and stage).  A
#: patch of up to 128 components is one function: the fused loop.
CHUNK = 128
#: A patch without located elements gets the fused loop up to this many components (above
#: :data:`CHUNK`).  Measured (README, "Which patches get the fused loop";
#: ``benchmarks/FUSED_SIZE.md``: cold compile in CPU seconds and CPU ns/step on the loaded
#: VM, chunked against fused): the saturating reentry tapes (130 components) 9.5 against
#: 13.6 s, 911 against 187 ns/step (4.9× faster; their C 375 on the quiet machine); ring 150 5.3 / 10.2 s, 1.9×
#: faster; ring 198 5.6 / 13.7 s, 2.1×; the sling load (225) 8.1 / 22.1 s and 0.83× (its
#: function generators' calls dominate the step); ring 396 7 / 42 s, 1.2×.  A located patch's
#: fused step (trial step, search, partial step, event written out) compiles longest:
#: 14.4 / 22.4 s at 130 components (4.1× faster), so it keeps the fused loop up to
#: :data:`CHUNK` only.
FUSED_UP_TO = 160
METHODS = {"euler": 0, "heun": 1, "rk4": 2}
KERNEL_KINDS = ("auto", "straight", "table", "fast")


def cache_dir() -> Path:
    """The directory of generated kernel sources (``$HYBRIDSIM_CACHE/kernels``)."""
    return cache_subdir("kernels")


def _support_digest() -> str:
    """A hash of the compiled helpers the kernels call.  numba's cache checks only the cached
    function's own file, so a change in :mod:`hybridsim.machine.support` (or in the wall
    clock of :mod:`hybridsim.machine.wallclock`, or in the compiler pipeline of
    :mod:`hybridsim.machine.pipeline`) must give the generated kernels a new name
    (and so a fresh compile)."""
    from . import pipeline, support, wallclock
    return hashlib.sha256(Path(support.__file__).read_bytes()
                          + Path(wallclock.__file__).read_bytes()
                          + Path(pipeline.__file__).read_bytes()).hexdigest()[:12]


def _load_module(source: str, stem: str) -> ModuleType:
    """Write ``source`` to the cache (once, atomically) and import it."""
    source = f"# compiled helpers: hybridsim.machine.support {_support_digest()}\n" + source
    digest = hashlib.sha256(source.encode()).hexdigest()[:16]
    name = f"hybridsim_kernel_{stem}_{digest}"
    if name in sys.modules:
        return sys.modules[name]
    path = cache_dir() / f"{name}.py"
    try:
        whole = path.read_bytes() == source.encode()
    except FileNotFoundError:
        whole = None
    except OSError:
        whole = False
    if not whole:
        if whole is False:   # truncated, emptied or garbage (a killed writer, a full disk …)
            warn_damaged(path, "a truncated or garbage kernel source")
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(source, encoding="utf-8")
        os.replace(tmp, path)
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    from . import support, wallclock
    for m in (module, support, wallclock):   # warm loads skip numba's registry refresh
        load_without_refresh(m)
    return module


@dataclass
class Kernel:
    """A compiled patch: its layout, module (start/stage/run loop) and op program.

    Python steps the machine through one entry, ``run_schedule`` (a plain stretch of steps
    is one interval without DACs), and ``run_batch`` for many runs: each entry point is
    compiled with its own copy of the run loop, so a second stepping entry (``run_steps``,
    still the loop's inner function in the generic kernels) would cost a wiring's cold
    compile again."""

    patch: Patch
    layout: Layout
    kind: str
    module: ModuleType
    prog: tuple
    source_path: str
    compile_seconds: dict = field(default_factory=dict)

    def _timed(self, name: str, fn, *args):
        if name in self.compile_seconds:     # every call after the first: the call alone
            return fn(*args)
        stage(f"compiling the kernel: {name} ({self.kind}, {len(self.patch.components)} components; "
              "once per wiring, then from the disk cache)")
        t0 = time.perf_counter()
        with interrupt_held():     # a Ctrl-C inside numba's compiler would leave it half done
            out = heal_call(fn, *args)
        self.compile_seconds[name] = time.perf_counter() - t0
        return out

    def start(self, *args):
        return self._timed("start", self.module.start, *args)

    def run_schedule(self, *args):
        return self._timed("run_schedule", self.module.run_schedule, *args)

    def run_paced(self, *args):
        return self._timed("run_paced", self.module.run_paced, *args)

    def run_batch(self, *args):
        return self._timed("run_batch", self.module.run_batch, *args)


def _dummy_prog() -> tuple:
    z = np.zeros((1, 10), dtype=np.int64)
    return (z, np.zeros(2, dtype=np.int64), np.zeros(2), np.zeros((1, 10), dtype=np.int64))


def choose_kind(patch: Patch, kind: str = "auto") -> str:
    if kind not in KERNEL_KINDS:
        raise ValueError(f"kernel kind {kind!r}: expected one of {KERNEL_KINDS}")
    if kind == "auto":
        return "table" if len(patch.components) > TABLE_THRESHOLD else "straight"
    return kind


def fused_loop(patch: Patch) -> bool:
    """Whether the straight-line kernel of ``patch`` is one function (the fused loop) rather
    than chunks of :data:`CHUNK` components: up to :data:`CHUNK` components, or up to
    :data:`FUSED_UP_TO` without located elements (a cold compile about that of the
    122-component study tape, for a step 2-5 times faster than the chunks')."""
    n = len(patch.components)
    return n <= CHUNK or (n <= FUSED_UP_TO and not located(patch))


def compile_kernel(patch: Patch, kind: str = "auto") -> Kernel:
    """The kernel for ``patch`` (generated and imported once per wiring; numba caches on disk)."""
    layout = Layout(patch)
    kind = choose_kind(patch, kind)
    if kind == "table":
        prog = table_program(patch, layout)
        module = (_load_module(TABLE_LOCATE_SOURCE, "table_located") if prog[9][1] > 0
                  else _load_module(TABLE_SOURCE, "table"))
    else:
        chunk = None if fused_loop(patch) else CHUNK
        rounding = "fast" if kind == "fast" else "exact"
        module = _load_module(straight_line_source(patch, layout, chunk, rounding=rounding),
                              patch.wiring_key())
        prog = _dummy_prog()
    return Kernel(patch=patch, layout=layout, kind=kind, module=module, prog=prog,
                  source_path=module.__file__)
