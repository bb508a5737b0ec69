"""Fixed-step classical RK4 integration of ``state_derivative.derivative``: one aircraft or a batch.

One implementation serves a single aircraft and a batch: ``step_batch`` is a ``prange`` loop
that calls ``step_into`` on each row, so a row of a batch equals the single run bit for bit.
A step whose result is non-finite or beyond physical bounds (``state_derivative.check_state``) stops
and keeps the last good state, so a diverged state is never returned.
"""

from __future__ import annotations

import numpy as np
from numba import carray, njit, prange, types
from numba.core import cgutils
from numba.extending import intrinsic, overload

from . import conventions as cv
from .state_derivative import check_state, derivative

# scratch rows used by one RK4 step: k1..k4, the trial state, and an output buffer
N_WORK = 6
WORK_WIDTH = max(cv.N_STATE_MAX, cv.N_AUX)


@intrinsic
def _address_as_voidptr(typingctx, address):
    """The integer ``address`` as a void pointer (for ``numba.carray``)."""
    sig = types.voidptr(address)

    def codegen(context, builder, signature, args):
        return builder.inttoptr(args[0], cgutils.voidptr_t)

    return sig, codegen


def raw_view(a):
    """``a`` itself outside compiled code; see the compiled overload below."""
    return a


@overload(raw_view)
def _raw_view(a):
    """In compiled code: a view of a C-contiguous array that carries no reference count.

    Every ``x[i]`` a batch loop takes is a new array view, and numba increments and decrements
    an atomic reference count for each: with the dozen row views of an env step that costs
    about a tenth of the step (measured: 0.70 -> 0.62 us per derivative evaluation called
    on row views). A view of a ``numba.carray`` of the same memory has no count to keep. Only
    for arrays the caller holds for the whole call (the kernels' arguments), never for a
    temporary the compiled code owns (numba frees it after its last use), and never in a
    function with a ``prange`` loop (the parallel loop's own stores into it are lost; in a
    function it calls they are kept). Any other layout or dtype is passed through unchanged.
    """
    if isinstance(a, types.Array) and a.layout == "C" and a.dtype in (types.float64, types.int64):
        dt = np.float64 if a.dtype == types.float64 else np.int64

        def impl(a):
            return carray(_address_as_voidptr(a.ctypes.data), a.shape, dt)

        return impl
    return lambda a: a


@njit(cache=True, error_model="numpy")
def step_into(x, u, wind, prm, dt, n_sub, x_out, aux, work) -> int:
    """``step`` with caller-provided scratch ``work`` (N_WORK, WORK_WIDTH): no allocation.

    The batch kernels give each row its own scratch, so parallel rows never touch the
    allocator; the arithmetic is exactly ``step``'s.
    """
    n = x.shape[0]  # N_STATE (N_STATE_FLAP, N_STATE_FLAP_LAG with rotor dynamics), or N_RIGID
    # the caller holds every argument for the call: views without reference counts (raw_view)
    x, u, wind, prm, x_out, aux, work = raw_view(x), raw_view(u), raw_view(wind), raw_view(prm), \
        raw_view(x_out), raw_view(aux), raw_view(work)
    k1 = work[0, :n]
    k2 = work[1, :n]
    k3 = work[2, :n]
    k4 = work[3, :n]
    xt = work[4, :n]
    want_aux = aux.shape[0] > 0
    if not want_aux:
        aux = work[5, : cv.N_AUX]
    for i in range(n):
        x_out[i] = x[i]
    # Every evaluation after this call's first starts its inflow solves from the previous
    # one's inflows (``derivative(..., warm=True)``, in ``aux``, which this call has written by
    # then); the first starts cold, so the step depends on its inputs only.
    for s in range(n_sub):
        derivative(x_out, u, wind, prm, k1, aux, s > 0)
        for i in range(n):
            xt[i] = x_out[i] + 0.5 * dt * k1[i]
        derivative(xt, u, wind, prm, k2, aux, True)
        for i in range(n):
            xt[i] = x_out[i] + 0.5 * dt * k2[i]
        derivative(xt, u, wind, prm, k3, aux, True)
        for i in range(n):
            xt[i] = x_out[i] + dt * k3[i]
        derivative(xt, u, wind, prm, k4, aux, True)
        for i in range(n):
            xt[i] = x_out[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        status = check_state(xt)
        if status != cv.STATUS_OK:
            # the outputs at the last good state (the inflows of a diverging stage are no
            # start for them: cold)
            derivative(x_out, u, wind, prm, k1, aux, False, True)
            return status
        for i in range(n):
            x_out[i] = xt[i]
    if want_aux:  # the outputs at the new state; dx is not needed
        derivative(x_out, u, wind, prm, k1, aux, n_sub > 0, True)
    return cv.STATUS_OK


@njit(cache=True, error_model="numpy")
def step(x, u, wind, prm, dt, n_sub, x_out, aux) -> int:
    """Advance ``x`` by ``n_sub`` classical RK4 steps of ``dt`` s with held controls and wind.

    Writes the new state to ``x_out`` and the outputs at the new state to ``aux`` (pass an
    empty array to skip that extra evaluation); returns a status code
    (``conventions.STATUS_*``). On a non-OK status the integration stops and
    ``x_out`` holds the last good state, so a diverged state is never returned.
    """
    work = np.empty((N_WORK, WORK_WIDTH))
    return step_into(x, u, wind, prm, dt, n_sub, x_out, aux, work)


@njit(cache=True, parallel=True, error_model="numpy")
def step_batch(x, u, wind, prm, dt, n_sub, x_out, aux, status):
    """Batched ``step`` over rows: x (N, N_STATE), u (N, 4), wind (N, N_WIND), prm (N, P) -> x_out, aux, status.

    ``aux`` is (N, N_AUX), or (N, 0) to skip the outputs (one derivative evaluation fewer).
    Each row runs exactly the code of ``step``, so a row equals its single-aircraft run.
    """
    # no raw_view here: a prange loop's own stores into a raw view are lost (numba 0.6x
    # parfors); step_into takes its raw views inside each row
    work = np.empty((x.shape[0], N_WORK, WORK_WIDTH))
    for i in prange(x.shape[0]):
        status[i] = step_into(x[i], u[i], wind[i], prm[i], dt, n_sub, x_out[i], aux[i], work[i])


@njit(cache=True, error_model="numpy")
def simulate(x0, u, wind, prm, dt, n_steps, out):
    """Fly ``n_steps`` RK4 steps with held inputs; ``out`` (n_steps+1, len(x0)) gets the history.

    Returns the number of steps completed (fewer than ``n_steps`` if the state diverged).
    """
    aux = np.empty(0)
    work = np.empty((N_WORK, WORK_WIDTH))
    for i in range(x0.shape[0]):
        out[0, i] = x0[i]
    for k in range(n_steps):
        s = step_into(out[k], u, wind, prm, dt, 1, out[k + 1], aux, work)
        if s != cv.STATUS_OK:
            return k
    return n_steps


_NOTICE_SHOWN = False


def compile_notice() -> None:
    """Print one line to stderr when the kernels are about to compile (no numba cache yet:
    a first run, or the cache was cleared), once per process; later runs load the cache."""
    global _NOTICE_SHOWN
    if _NOTICE_SHOWN:
        return
    _NOTICE_SHOWN = True
    import os
    import sys

    from .state_derivative import derivative

    try:
        index = derivative._cache._cache_file._index_path  # numba's cache index of the model
    except AttributeError:  # pragma: no cover - another numba layout: say nothing
        return
    if not os.path.exists(index):
        print("heligym: compiling the flight-model kernels (first run; about 5-10 s, cached afterwards)",
              file=sys.stderr, flush=True)
