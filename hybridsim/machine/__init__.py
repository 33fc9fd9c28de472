"""The analog console: component vocabulary, patchboards, ordering, code generation,
compiled kernels and the console itself."""
from .cache import configure_numba

configure_numba()   # before numba is imported: its cache goes under $HYBRIDSIM_CACHE (see cache.py)
from .components import COMPONENT_TYPES
from .console import AnalogConsole, BatchResult, MachineState, Overload, Trace
from .kernel import Kernel, compile_kernel
from .layout import Layout
from .patchboard import Component, Patch, Wire, load_patchboard, patch_from_mapping

__all__ = ["COMPONENT_TYPES", "AnalogConsole", "BatchResult", "MachineState", "Overload", "Trace",
           "Kernel", "compile_kernel", "Layout", "Component", "Patch", "Wire", "load_patchboard",
           "patch_from_mapping"]
