"""Numba types each ``a * b`` and ``x[i]`` afresh: a memo of the answers for the first compile.

Typing an operator call walks every template registered for the operator (the number rules,
the numpy array rules, ...) and rates each candidate signature; Numba does this again for the
same argument types at every one of the thousands of operations in the kernels, once when it
infers types and again when it lowers the code. The answer depends only on the operator and
the argument types, so :func:`install` keeps it: about a tenth of the first compile of the ray
kernels (15.3 s of CPU against 16.4-18.8 s, measured back to back at load 3).

Only answers from Numba's own rule tables are kept (the implementation key Numba records for
the signature is the operator itself); a call resolved through an ``@overload`` — whose build
may depend on the caller's compile flags — is typed afresh every time, as before.
"""

from __future__ import annotations

import operator

from numba.core import types

OPERATORS = frozenset(getattr(operator, name) for name in dir(operator) if not name.startswith("_"))
ORIGINAL = getattr(types.Function, "get_call_type", None)  # Numba's own, before install()
MEMO: dict = {}  # (function type, typing context, argument types) -> signature


def install() -> bool:
    """Put the memo in front of ``numba.core.types.Function.get_call_type`` (once); ``False``
    where this Numba has no such method, which leaves Numba as it is."""
    original, memo = ORIGINAL, MEMO
    if original is None:
        return False
    if getattr(types.Function.get_call_type, "memoised", False):
        return True

    def get_call_type(self, context, args, kws):
        if kws or self.typing_key not in OPERATORS:
            return original(self, context, args, kws)
        key = (self, context, tuple(args))
        try:
            return memo[key]
        except KeyError:
            pass
        except TypeError:  # an argument type that cannot be hashed: no memo
            return original(self, context, args, kws)
        signature = original(self, context, args, kws)
        if signature is not None and self._impl_keys.get(signature.args) is self.typing_key:
            memo[key] = signature
        return signature

    get_call_type.memoised = True
    types.Function.get_call_type = get_call_type
    return True
