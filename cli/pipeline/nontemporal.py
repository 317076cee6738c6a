"""Non-temporal stores of whole cache lines for the generated numba batch loop.

The n = 4 batch writes 44 fused columns a frame; a plain store first reads each line it
writes (a read for ownership), so the DRAM traffic is about twice the bytes stored. A
non-temporal store of a whole 64-byte line goes to memory without that read and without
evicting the caches' other lines. The loop gathers ``fastpath.GROUP`` (16) frames of each
column in a scratch row of two lines (:mod:`cli.pipeline.fastpath`, ``_LOOP``) and writes
each line with :func:`line_store`; :func:`store_fence` at the end of each chunk makes the stores visible
to the other threads and to the caller in order (they are weakly ordered).

Imported only by the generated module (numba must be installed).
"""
from __future__ import annotations

import platform

from llvmlite import ir
from numba import types
from numba.extending import intrinsic

__all__ = ["LINE", "line_store", "store_fence"]

#: Bytes of a cache line (eight float64): :func:`line_store`'s destination must be aligned
#: to it.
LINE = 64
_X86 = platform.machine().lower() in ("x86_64", "amd64", "i386", "i686")


@intrinsic
def line_store(typingctx, dst, src):
    """Copy the eight float64 at address ``src`` (any alignment) to the 64-byte aligned
    address ``dst`` as one non-temporal store (``!nontemporal``: ``vmovntpd`` on x86)."""
    sig = types.void(types.intp, types.intp)

    def codegen(context, builder, signature, args):
        line = ir.VectorType(ir.DoubleType(), 8)
        value = builder.load(builder.inttoptr(args[1], line.as_pointer()), align=8)
        store = builder.store(value, builder.inttoptr(args[0], line.as_pointer()), align=LINE)
        store.set_metadata("nontemporal",
                           builder.module.add_metadata([ir.Constant(ir.IntType(32), 1)]))
        return context.get_dummy_value()

    return sig, codegen


@intrinsic
def store_fence(typingctx):
    """Order this thread's earlier non-temporal stores before its later stores (``sfence``
    on x86, a sequentially consistent fence elsewhere)."""
    sig = types.void()

    def codegen(context, builder, signature, args):
        if _X86:
            fence = builder.module.declare_intrinsic("llvm.x86.sse.sfence",
                                                     fnty=ir.FunctionType(ir.VoidType(), []))
            builder.call(fence, [])
        else:  # pragma: no cover - depends on the machine
            builder.fence("seq_cst")
        return context.get_dummy_value()

    return sig, codegen
