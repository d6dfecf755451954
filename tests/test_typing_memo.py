"""The typing memo answers what Numba answers, and keeps nothing an @overload resolved."""

import operator
import os

import numpy as np
import pytest
from numba import njit, types
from numba.core.registry import cpu_target
from numba.extending import models, overload, register_model

from raster_edu.core import typing_memo

ARGUMENTS = [
    (operator.mul, (types.float64, types.float64)),
    (operator.add, (types.int64, types.float64)),
    (operator.lt, (types.float32, types.int32)),
    (operator.getitem, (types.Array(types.float64, 2, "C"), types.UniTuple(types.int64, 2))),
    (operator.getitem, (types.Array(types.int32, 1, "C"), types.IntegerLiteral(3))),
    (operator.truediv, (types.int64, types.int64)),
]


@pytest.mark.parametrize(("op", "args"), ARGUMENTS, ids=[f"{op.__name__}{args}" for op, args in ARGUMENTS])
def test_the_memo_gives_the_signature_numba_gives(op, args):
    assert typing_memo.install()
    context = cpu_target.typing_context
    context.refresh()  # the registries load at the first compile otherwise
    function = context.resolve_value_type(op)
    fresh = typing_memo.ORIGINAL(function, context, args, {})
    assert fresh is not None
    first = function.get_call_type(context, args, {})
    again = function.get_call_type(context, args, {})  # from the memo
    assert first == fresh and again == fresh and again.return_type == fresh.return_type


class Pair(types.Type):
    def __init__(self):
        super().__init__(name="TestMemoPair")


register_model(Pair)(models.OpaqueModel)


@overload(operator.add)
def _add_pairs(a, b):
    if isinstance(a, Pair) and isinstance(b, Pair):
        return lambda a, b: 0


@pytest.mark.skipif(os.environ.get("NUMBA_DISABLE_JIT") == "1", reason="an overload is typed by compiling it")
def test_an_operator_resolved_by_an_overload_is_not_kept():
    context = cpu_target.typing_context
    context.refresh()  # the registries load at the first compile otherwise
    function = context.resolve_value_type(operator.add)
    before = len(typing_memo.MEMO)
    assert function.get_call_type(context, (Pair(), Pair()), {}) is not None
    assert not [key for key in typing_memo.MEMO if isinstance(key[2][0], Pair)]
    assert len(typing_memo.MEMO) == before


def test_kernels_compiled_with_the_memo_compute_what_python_does():
    @njit
    def mixed(a, i, x):
        return a[i, 1] * x + a[i, 0] / (i + 1) - (x < i)

    a = np.arange(6.0).reshape(3, 2)
    for i, x in ((0, 2.5), (2, -1.0)):
        assert mixed(a, i, x) == a[i, 1] * x + a[i, 0] / (i + 1) - (x < i)
