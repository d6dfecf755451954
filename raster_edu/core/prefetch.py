"""``prefetch(array, i)``: ask the processor to bring an array element into cache ahead of use.

The rasterizer visits triangles in bin order, and each one's corners and window coordinates sit
at scattered places in arrays far larger than the caches: without help, every triangle waits
on a few trips to main memory before its first pixel. Naming a triangle a few places ahead lets
those trips overlap the work on the present one (LLVM's ``llvm.prefetch``, one instruction; it
never faults, so an index past the end is harmless, but callers stay in bounds anyway).
"""

from __future__ import annotations

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic, overload


def prefetch(array, index) -> None:
    """Prefetch ``array[index]`` (``index`` along the first axis) for reading, to be kept in every
    cache level. In Python (and with ``NUMBA_DISABLE_JIT=1``) it does nothing."""


@overload(prefetch, jit_options={"cache": True})
def _prefetch_compiled(array, index):
    if isinstance(array, types.Array) and isinstance(index, types.Integer):
        return lambda array, index: _prefetch_instruction(array, index)
    return None


@intrinsic
def _prefetch_instruction(typingctx, array, index):
    """The ``llvm.prefetch`` of ``array[index, 0, ...]``."""
    if not isinstance(array, types.Array) or not isinstance(index, types.Integer):
        return None

    def codegen(context, builder, signature, args):
        array_type = signature.args[0]
        view = context.make_array(array_type)(context, builder, args[0])
        zero = context.get_constant(types.intp, 0)
        position = [context.cast(builder, args[1], signature.args[1], types.intp)]
        position += [zero] * (array_type.ndim - 1)
        pointer = cgutils.get_item_pointer(context, builder, array_type, view, position, wraparound=False)
        i8p = ir.IntType(8).as_pointer()
        i32 = ir.IntType(32)
        function = cgutils.get_or_insert_function(
            builder.module, ir.FunctionType(ir.VoidType(), [i8p, i32, i32, i32]), "llvm.prefetch.p0"
        )
        # read (0), keep in every level (3), data cache (1)
        builder.call(function, [builder.bitcast(pointer, i8p), i32(0), i32(3), i32(1)])
        return context.get_dummy_value()

    return types.void(array, index), codegen
