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
    v2 = v[2]
    v3 = v[3]
    v4 = v[4]
    v5 = v[5]
    v6 = v[6]
    v7 = v[7]
    v8 = v[8]
    v9 = v[9]
    v10 = v[10]
    v11 = v[11]
    v12 = v[12]
    p0 = p[0]
    p1 = p[1]
    p2 = p[2]
    p3 = p[3]
    p4 = p[4]
    place = 0
    node = 0
    n = 0
    if place == 0:
        k = -1
        if (v0 >= (p0 - p4)):
            k = 0
        if (v0 < (p0 - p4)):
            if k >= 0:
                return (-1, -1)
            k = 1
        if k == 0:
            place = 5
            node = 1
            n += 1
        elif k == 1:
            place = 1
            node = 2
            n += 1
    if place == 1:
        k = -1
        if ((v4 >= (net_mx(net_mx(v4, v5), v6) - p4)) and (v4 >= (p1 - p4))):
            k = 5
        if (((v4 < (net_mx(net_mx(v4, v5), v6) - p4)) and (v5 >= (net_mx(net_mx(v4, v5), v6) - p4))) and (v5 >= (p1 - p4))):
            if k >= 0:
                return (-1, -1)
            k = 6
        if (((v4 < (net_mx(net_mx(v4, v5), v6) - p4)) and (v5 < (net_mx(net_mx(v4, v5), v6) - p4))) and (v6 >= (p1 - p4))):
            if k >= 0:
                return (-1, -1)
            k = 7
        if k < 0:
            if True:
                k = 8
        if k == 5:
            place = 6
            node = 3
            n += 1
        elif k == 6:
            place = 7
            node = 4
            n += 1
        elif k == 7:
            place = 8
            node = 5
            n += 1
        elif k == 8:
            place = 2
            node = 6
            n += 1
    if place == 2:
        k = -1
        if (((v7 >= (net_mx(net_mx(v7, v8), v9) - p4)) and (v7 >= (p2 - p4))) and ((v1 + v11) > ((v2 + v12) + p4))):
            k = 9
        if (((v7 >= (net_mx(net_mx(v7, v8), v9) - p4)) and (v7 >= (p2 - p4))) and ((v1 + v11) <= ((v2 + v12) + p4))):
            if k >= 0:
                return (-1, -1)
            k = 10
        if ((((v7 < (net_mx(net_mx(v7, v8), v9) - p4)) and (v8 >= (net_mx(net_mx(v7, v8), v9) - p4))) and (v8 >= (p2 - p4))) and ((v1 + v10) > ((v3 + v12) + p4))):
            if k >= 0:
                return (-1, -1)
            k = 11
        if ((((v7 < (net_mx(net_mx(v7, v8), v9) - p4)) and (v8 >= (net_mx(net_mx(v7, v8), v9) - p4))) and (v8 >= (p2 - p4))) and ((v1 + v10) <= ((v3 + v12) + p4))):
            if k >= 0:
                return (-1, -1)
            k = 12
        if ((((v7 < (net_mx(net_mx(v7, v8), v9) - p4)) and (v8 < (net_mx(net_mx(v7, v8), v9) - p4))) and (v9 >= (p2 - p4))) and ((v3 + v11) > ((v2 + v10) + p4))):
            if k >= 0:
                return (-1, -1)
            k = 13
        if ((((v7 < (net_mx(net_mx(v7, v8), v9) - p4)) and (v8 < (net_mx(net_mx(v7, v8), v9) - p4))) and (v9 >= (p2 - p4))) and ((v3 + v11) <= ((v2 + v10) + p4))):
            if k >= 0:
                return (-1, -1)
            k = 14
        if k < 0:
            if True:
                k = 15
        if k == 9:
            place = 6
            node = 7
            n += 1
        elif k == 10:
            place = 7
            node = 8
            n += 1
        elif k == 11:
            place = 6
            node = 9
            n += 1
        elif k == 12:
            place = 8
            node = 10
            n += 1
        elif k == 13:
            place = 8
            node = 11
            n += 1
        elif k == 14:
            place = 7
            node = 12
            n += 1
        elif k == 15:
            place = 3
            node = 13
            n += 1
    if place == 3:
        k = -1
        if (((v10 >= (net_mx(net_mx(v10, v11), v12) - p4)) and (v10 > (p3 + p4))) and (v1 > (v2 + p4))):
            k = 16
        if (((v10 >= (net_mx(net_mx(v10, v11), v12) - p4)) and (v10 > (p3 + p4))) and (v1 <= (v2 + p4))):
            if k >= 0:
                return (-1, -1)
            k = 17
        if ((((v10 < (net_mx(net_mx(v10, v11), v12) - p4)) and (v11 >= (net_mx(net_mx(v10, v11), v12) - p4))) and (v11 > (p3 + p4))) and (v1 > (v3 + p4))):
            if k >= 0:
                return (-1, -1)
            k = 18
        if ((((v10 < (net_mx(net_mx(v10, v11), v12) - p4)) and (v11 >= (net_mx(net_mx(v10, v11), v12) - p4))) and (v11 > (p3 + p4))) and (v1 <= (v3 + p4))):
            if k >= 0:
                return (-1, -1)
            k = 19
        if ((((v10 < (net_mx(net_mx(v10, v11), v12) - p4)) and (v11 < (net_mx(net_mx(v10, v11), v12) - p4))) and (v12 > (p3 + p4))) and (v3 > (v2 + p4))):
            if k >= 0:
                return (-1, -1)
            k = 20
        if ((((v10 < (net_mx(net_mx(v10, v11), v12) - p4)) and (v11 < (net_mx(net_mx(v10, v11), v12) - p4))) and (v12 > (p3 + p4))) and (v3 <= (v2 + p4))):
            if k >= 0:
                return (-1, -1)
            k = 21
        if k < 0:
            if True:
                k = 22
        if k == 16:
            place = 6
            node = 14
            n += 1
        elif k == 17:
            place = 7
            node = 15
            n += 1
        elif k == 18:
            place = 6
            node = 16
            n += 1
        elif k == 19:
            place = 8
            node = 17
            n += 1
        elif k == 20:
            place = 8
            node = 18
            n += 1
        elif k == 21:
            place = 7
            node = 19
            n += 1
        elif k == 22:
            place = 4
            node = 20
            n += 1
    if place == 4:
        k = -1
        if (v1 >= (net_mx(net_mx(v1, v2), v3) - p4)):
            k = 2
        if ((v1 < (net_mx(net_mx(v1, v2), v3) - p4)) and (v2 >= (net_mx(net_mx(v1, v2), v3) - p4))):
            if k >= 0:
                return (-1, -1)
            k = 3
        if ((v1 < (net_mx(net_mx(v1, v2), v3) - p4)) and (v2 < (net_mx(net_mx(v1, v2), v3) - p4))):
            if k >= 0:
                return (-1, -1)
            k = 4
        if k == 2:
            place = 6
            node = 21
            n += 1
        elif k == 3:
            place = 7
            node = 22
            n += 1
        elif k == 4:
            place = 8
            node = 23
            n += 1
    if n > 60:
        return (-1, -1)
    if place == 5:
        return (0, node)
    elif place == 6:
        return (1, node)
    elif place == 7:
        return (2, node)
    elif place == 8:
        return (3, node)
    return (-1, -1)

@njit(cache=True, error_model='numpy', nogil=True)
def run_rows(values, p, outcome, path):
    for i in range(values.shape[0]):
        outcome[i], path[i] = net(values[i], p)
