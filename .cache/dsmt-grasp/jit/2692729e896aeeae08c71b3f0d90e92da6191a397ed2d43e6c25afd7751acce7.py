import math
import numpy as np
from numba import njit, prange

@njit(cache=True, error_model='numpy', nogil=True)
def neutro3(t0, t1, t2, c_total, c_pair):
    hi = t0 if t0 > t1 else t1
    hi = t2 if t2 > hi else hi
    lo = t0 if t0 < t1 else t1
    lo = t2 if t2 < lo else lo
    theta = 1.0 - (hi - lo) / c_total
    if theta < 0.0:
        theta = 0.0
    slot = (1.0 - theta) / 3
    s0 = 0.0
    s1 = 0.0
    s2 = 0.0
    f = abs(t0 - t1) / c_pair
    if f > 1.0:
        f = 1.0
    u01 = slot * (1.0 - f)
    if t1 > t0:
        s1 += slot * f
    else:
        s0 += slot * f
    f = abs(t0 - t2) / c_pair
    if f > 1.0:
        f = 1.0
    u02 = slot * (1.0 - f)
    if t2 > t0:
        s2 += slot * f
    else:
        s0 += slot * f
    f = abs(t1 - t2) / c_pair
    if f > 1.0:
        f = 1.0
    u12 = slot * (1.0 - f)
    if t2 > t1:
        s2 += slot * f
    else:
        s1 += slot * f
    return s0, s1, s2, u01, u02, u12, 0.0 + theta
@njit(cache=True, error_model='numpy', nogil=True)
def neutro3r(t0, t1, t2, c_total, c_pair):
    hi = t0 if t0 > t1 else t1
    hi = t2 if t2 > hi else hi
    lo = t0 if t0 < t1 else t1
    lo = t2 if t2 < lo else lo
    theta = 1.0 - (hi - lo) * c_total
    if theta < 0.0:
        theta = 0.0
    slot = (1.0 - theta) / 3
    s0 = 0.0
    s1 = 0.0
    s2 = 0.0
    f = abs(t0 - t1) * c_pair
    if f > 1.0:
        f = 1.0
    u01 = slot * (1.0 - f)
    if t1 > t0:
        s1 += slot * f
    else:
        s0 += slot * f
    f = abs(t0 - t2) * c_pair
    if f > 1.0:
        f = 1.0
    u02 = slot * (1.0 - f)
    if t2 > t0:
        s2 += slot * f
    else:
        s0 += slot * f
    f = abs(t1 - t2) * c_pair
    if f > 1.0:
        f = 1.0
    u12 = slot * (1.0 - f)
    if t2 > t1:
        s2 += slot * f
    else:
        s1 += slot * f
    return s0, s1, s2, u01, u02, u12, 0.0 + theta
@njit(cache=True, error_model='numpy', nogil=True)
def fuse(a, b):
    a0, a1, a2, a3, a4, a5, a6, = a
    b0, b1, b2, b3, b4, b5, b6, = b
    s0 = b0 + b3 + b4 + b6
    s1 = b1 + b3 + b5 + b6
    s2 = b2 + b4 + b5 + b6
    s3 = b0 + b4
    s4 = b1 + b5
    s5 = b3 + b6
    s6 = b0 + b3
    s7 = b2 + b5
    s8 = b4 + b6
    s9 = b1 + b3
    s10 = b2 + b4
    s11 = b5 + b6
    return (a0 * s0 + a3 * s3 + a4 * s6 + a6 * b0, a1 * s1 + a3 * s4 + a5 * s9 + a6 * b1, a2 * s2 + a4 * s7 + a5 * s10 + a6 * b2, a3 * s5 + a6 * b3, a4 * s8 + a6 * b4, a5 * s11 + a6 * b5, a6 * b6, a0 * b1 + a1 * b0, a0 * b2 + a2 * b0, a1 * b2 + a2 * b1, a0 * b5 + a5 * b0, a1 * b4 + a4 * b1, a2 * b3 + a3 * b2, 0.0 * a0, 0.0 * a0,)
@njit(cache=True, error_model='numpy', nogil=True)
def fold(a, b):
    a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13, a14, = a
    b0, b1, b2, b3, b4, b5, b6, = b
    s0 = b0 + b3 + b4 + b6
    s1 = b1 + b3 + b5 + b6
    s2 = b2 + b4 + b5 + b6
    s3 = b0 + b4
    s4 = b1 + b5
    s5 = b3 + b6
    s6 = b0 + b3
    s7 = b2 + b5
    s8 = b4 + b6
    s9 = b1 + b3
    s10 = b2 + b4
    s11 = b5 + b6
    s12 = b0 + b1 + b3 + b4 + b5 + b6
    s13 = b0 + b2 + b3 + b4 + b5 + b6
    s14 = b1 + b2 + b3 + b4 + b5 + b6
    s15 = b0 + b3 + b4 + b5 + b6
    s16 = b1 + b3 + b4 + b5 + b6
    s17 = b2 + b3 + b4 + b5 + b6
    s18 = b3 + b4 + b5 + b6
    s19 = b0 + b1 + b2 + b3 + b4 + b5 + b6
    return (a0 * s0 + a3 * s3 + a4 * s6 + a6 * b0, a1 * s1 + a3 * s4 + a5 * s9 + a6 * b1, a2 * s2 + a4 * s7 + a5 * s10 + a6 * b2, a3 * s5 + a6 * b3, a4 * s8 + a6 * b4, a5 * s11 + a6 * b5, a6 * b6, a0 * b1 + a1 * b0 + a7 * s12 + a10 * b1 + a11 * b0, a0 * b2 + a2 * b0 + a8 * s13 + a10 * b2 + a12 * b0, a1 * b2 + a2 * b1 + a9 * s14 + a11 * b2 + a12 * b1, a0 * b5 + a5 * b0 + a10 * s15 + a13 * b0, a1 * b4 + a4 * b1 + a11 * s16 + a13 * b1, a2 * b3 + a3 * b2 + a12 * s17 + a13 * b2, a13 * s18, a7 * b2 + a8 * b1 + a9 * b0 + a14 * s19,)
@njit(cache=True, error_model='numpy', nogil=True)
def lift(a):
    a0, a1, a2, a3, a4, a5, a6, = a
    return (a0, a1, a2, a3, a4, a5, a6, 0.0 * a0, 0.0 * a0, 0.0 * a0, 0.0 * a0, 0.0 * a0, 0.0 * a0, 0.0 * a0, 0.0 * a0,)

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
    if n > 10000:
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

@njit(cache=True, error_model='numpy', nogil=True, inline='always')
def observe(truths, i, o, rel, c_total, c_pair, observers):
    # c_total, c_pair < 0: their exact reciprocals, negated (see dsmt.kernels.neutro3r)
    t0 = truths[i, o, 0]
    t1 = truths[i, o, 1]
    t2 = truths[i, o, 2]
    if t0 >= 0.0 and t0 <= 1.0 and t1 >= 0.0 and t1 <= 1.0 and t2 >= 0.0 and t2 <= 1.0:
        if c_total < 0.0:
            m = neutro3r(t0, t1, t2, -c_total, -c_pair)
        else:
            m = neutro3(t0, t1, t2, c_total, c_pair)
        r = rel[o]
        if r != 1.0:
            m = (m[0] * r, m[1] * r, m[2] * r, m[3] * r, m[4] * r, m[5] * r,
                 m[6] * r + (1.0 - r))
        for j in range(7):
            observers[i, o, j] = m[j]
        return 0, m
    if math.isnan(t0) and math.isnan(t1) and math.isnan(t2):
        for j in range(7):
            observers[i, o, j] = math.nan
        return 0, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)
    return 1, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(cache=True, error_model='numpy', nogil=True, parallel=True)
def run(truths, rel, c_total, c_pair, p, observers, fused, outcome, path, bad, chunk):
    frames = truths.shape[0]
    count = truths.shape[1]
    for c in prange((frames + chunk - 1) // chunk):
        a = c * chunk
        b = min(frames, a + chunk)
        for i in range(a, b):
            st, m = observe(truths, i, 0, rel, c_total, c_pair, observers)
            if st:
                bad[c] = i * count
                break
            if count == 1:
                f = lift(m)
            else:
                st, m1 = observe(truths, i, 1, rel, c_total, c_pair, observers)
                if st:
                    bad[c] = i * count + 1
                    break
                f = fuse(m, m1)
                err = -1
                for o in range(2, count):
                    st, m1 = observe(truths, i, o, rel, c_total, c_pair, observers)
                    if st:
                        err = i * count + o
                        break
                    f = fold(f, m1)
                if err >= 0:
                    bad[c] = err
                    break
            fused[i, 0] = f[0]
            fused[i, 1] = f[1]
            fused[i, 2] = f[2]
            fused[i, 3] = f[3]
            fused[i, 4] = f[4]
            fused[i, 5] = f[5]
            fused[i, 6] = f[6]
            fused[i, 7] = f[7]
            fused[i, 8] = f[8]
            fused[i, 9] = f[9]
            fused[i, 10] = f[10]
            fused[i, 11] = f[11]
            fused[i, 12] = f[12]
            fused[i, 13] = f[13]
            fused[i, 14] = f[14]
            oc, pc = net((f[6], f[0], f[1], f[2], f[10], f[11], f[12], f[7], f[8], f[9], f[3], f[4], f[5]), p)
            outcome[i] = oc
            path[i] = pc
