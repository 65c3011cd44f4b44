#!/usr/bin/python3
# Recomputes the reference projections of tests/core/camera/model_projections_test.cpp
# with peers and the papers' formulas, independently of fslab: OpenCV's cv2.fisheye
# (kannala_brandt, and equidistant below 90 degrees) and cv2.omnidir (mei), mrcal
# (stereographic: LENSMODEL_STEREOGRAPHIC), and the published formulas in 50-digit
# arithmetic (mpmath) for the rest. Debian: python3-opencv, python3-mrcal, python3-mpmath.
# Prints the C++ table rows. The parameter sets are the first of each model in
# tests/core/camera/test_models.h.
import math

import cv2
import mpmath as mp
import mrcal
import numpy as np

mp.mp.dps = 50
DEG = math.pi / 180


def ray(theta_deg, phi_deg):
    t, p = mp.mpf(theta_deg) * mp.pi / 180, mp.mpf(phi_deg) * mp.pi / 180
    return [mp.sin(t) * mp.cos(p), mp.sin(t) * mp.sin(p), mp.cos(t)]


def radial(fx, fy, cx, cy, g, theta_deg, phi_deg):
    t, p = mp.mpf(theta_deg) * mp.pi / 180, mp.mpf(phi_deg) * mp.pi / 180
    return cx + fx * g(t) * mp.cos(p), cy + fy * g(t) * mp.sin(p)


rows = []


def row(model, theta, phi, u, v, source):
    rows.append(f'    {{"{model}", {theta}, {phi}, {float(u)!r}, {float(v)!r}}},  // {source}')


RAYS = [(10, 30), (45, 200), (80, 300), (100, 135)]

# equidistant 407.7, 407.7, 767.5, 767.5 (FOV 214): cv2.fisheye with D = 0 below 90 deg.
K = np.array([[407.7, 0, 767.5], [0, 407.7, 767.5], [0, 0, 1]])
for th, ph in RAYS:
    if th < 90:
        X = np.array([[[float(c) for c in ray(th, ph)]]])
        px = cv2.fisheye.projectPoints(X, np.zeros(3), np.zeros(3), K, np.zeros(4))[0][0][0]
        row("equidistant", th, ph, px[0], px[1], "cv2.fisheye, D = 0")
    else:
        u, v = radial(407.7, 407.7, 767.5, 767.5, lambda t: t, th, ph)
        row("equidistant", th, ph, u, v, "g = theta")

for th, ph in RAYS:
    u, v = radial(430.0, 430.0, 767.5, 767.5, lambda t: 2 * mp.sin(t / 2), th, ph)
    row("equisolid", th, ph, u, v, "g = 2 sin(theta / 2)")

for th, ph in RAYS:
    v3 = np.array([float(c) for c in ray(th, ph)])
    px = mrcal.project(v3, "LENSMODEL_STEREOGRAPHIC", np.array([300.0, 300.0, 767.5, 767.5]))
    row("stereographic", th, ph, px[0], px[1], "mrcal LENSMODEL_STEREOGRAPHIC")

for th, ph in RAYS[:3]:
    u, v = radial(700.0, 700.0, 767.5, 767.5, mp.sin, th, ph)
    row("orthographic", th, ph, u, v, "g = sin(theta)")

c = [1.0, 0.02, -0.06, 0.012, -0.0015]
for th, ph in RAYS:
    g = lambda t: sum(mp.mpf(ci) * t ** (i + 1) for i, ci in enumerate(c))
    u, v = radial(400.0, 400.0, 767.5, 767.5, g, th, ph)
    row("polynomial", th, ph, u, v, "g = sum c_i theta^i")

# kannala_brandt, OpenCV's fisheyeTest.Calibration result (the second set: FOV 180).
K = np.array([[558.478087865323, 0, 620.458515360843], [0, 560.506767351568, 381.939424848348], [0, 0, 1]])
D = np.array([-0.0014613319981768, -0.00329861110580401, 0.00605760088590183, -0.00374209380722371])
for th, ph in RAYS[:3]:
    X = np.array([[[float(c) for c in ray(th, ph)]]])
    px = cv2.fisheye.projectPoints(X, np.zeros(3), np.zeros(3), K, D)[0][0][0]
    row("kannala_brandt", th, ph, px[0], px[1], "cv2.fisheye.projectPoints")


def ds(fx, fy, cx, cy, xi, alpha, p):
    x, y, z = p
    d1 = mp.sqrt(x * x + y * y + z * z)
    k = xi * d1 + z
    d2 = mp.sqrt(x * x + y * y + k * k)
    den = alpha * d2 + (1 - alpha) * k
    return fx * x / den + cx, fy * y / den + cy


for th, ph in RAYS:
    u, v = ds(350.0, 349.2, 767.5, 766.0, mp.mpf("-0.2"), mp.mpf("0.59"), ray(th, ph))
    row("double_sphere", th, ph, u, v, "Usenko et al. 2018, eq. 40-41")


def eucm(fx, fy, cx, cy, alpha, beta, p):
    x, y, z = p
    d = mp.sqrt(beta * (x * x + y * y) + z * z)
    den = alpha * d + (1 - alpha) * z
    return fx * x / den + cx, fy * y / den + cy


for th, ph in RAYS:
    u, v = eucm(410.0, 409.0, 767.5, 767.5, mp.mpf("0.63"), mp.mpf("1.04"), ray(th, ph))
    row("eucm", th, ph, u, v, "Khomutenko et al. 2016, eq. 3")

# mei 860, 861, 767.5, 767.5, xi 1.1, [k1, k2, p1, p2]: cv2.omnidir.projectPoints.
K = np.array([[860.0, 0, 767.5], [0, 861.0, 767.5], [0, 0, 1]])
D = np.array([[-0.02, 0.005, 0.0005, -0.0003]])
for th, ph in RAYS:
    X = np.array([[[float(c) for c in ray(th, ph)]]])
    px = cv2.omnidir.projectPoints(X, np.zeros(3), np.zeros(3), K, 1.1, D)[0][0][0]
    row("mei", th, ph, px[0], px[1], "cv2.omnidir.projectPoints")

print("\n".join(rows))

# ocam: the sample's cam2world (OCamCalib's formula) at fixed pixels; the test checks that
# these rays project back onto them (and unproject to them).
pol = [mp.mpf(s) for s in "-5.517655e+002 0.000000e+000 8.372454e-004 -6.474789e-007 1.235631e-009".split()]
xc, yc = mp.mpf("381.777786"), mp.mpf("505.480427")  # row, column
for col, r in [(600.0, 300.0), (900.5, 700.25), (100.0, 50.0)]:
    xp, yp = r - xc, col - yc  # c = 1, d = e = 0
    rho = mp.sqrt(xp * xp + yp * yp)
    zp = sum(a * rho ** i for i, a in enumerate(pol))
    n = mp.sqrt(xp * xp + yp * yp + zp * zp)
    # ours (X, Y, Z) = OCam (y, x, -z)
    print(f'    {{{col}, {r}, {float(yp / n)!r}, {float(xp / n)!r}, {float(-zp / n)!r}}},  // cam2world')
