import math
import numpy as np
from numba import njit, prange

@njit(cache=True, error_model='numpy', nogil=True, inline='always')
def net_mx(a, b):
    return b if b > a else a

@njit(cache=True, error_model='numpy', nogil=True, inline='always')
def net_mn(a, b):
    return b if b < a else a

@njit(cache=True, error_model='numpy', nogil=True, inline='always')
def net_div(a, b, bad):
    if b == 0.0:
        bad[0] = 1
        return 0.0
    return a / b

@njit(cache=True, error_model='numpy', nogil=True)
def net(v, p):
    v0 = v[0]
    v1 = v[1]
    bad = np.zeros(1, np.uint8)
    place = 0
    node = 0
    n = 0
    if place == 0:
        k = -1
        g = ((v1 != 0.0) and (net_div(v0, v1, bad) > 1.0))
        if bad[0] != 0:
            return (-1, -1)
        if g:
            k = 0
        if k < 0:
            if True:
                k = 1
        if k < 0:
            g = (net_div(v0, v1, bad) > net_mx(net_mx(v0, v1), 1.0))
            if bad[0] != 0:
                return (-1, -1)
            if g:
                k = 2
        if k == 0:
            place = 1
            node = 1
            n += 1
        elif k == 1:
            place = 2
            node = 2
            n += 1
        elif k == 2:
            place = 2
            node = 3
            n += 1
    if n > 10000:
        return (-1, -1)
    if place == 1:
        return (0, node)
    elif place == 2:
        return (1, node)
    return (-1, -1)

@njit(cache=True, error_model='numpy', nogil=True)
def run_rows(values, p, outcome, path):
    for i in range(values.shape[0]):
        outcome[i], path[i] = net(values[i], p)
