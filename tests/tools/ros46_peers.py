#!/usr/bin/env python3
"""The peers of docs/calibration.md, "Stereo intrinsics and the baseline", on the corners of
the 46 ROS fisheye pairs (tests/data/calib/ros_fisheye_corners): OpenCV's cv::fisheye
(python3-opencv) and, where installed, mrcal (python3-mrcal, mrcal-calibrate-cameras).
Not a test (CI has no mrcal); run by hand:  python3 tests/tools/ros46_peers.py
Which pairs are kept and which views are dropped is fslab's result (calibrate_ros46_test)."""
import os, shutil, subprocess, sys, tempfile
import cv2
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
CORNERS = os.path.join(HERE, '..', 'data', 'calib', 'ros_fisheye_corners')
SIZE = (800, 503)
DROPPED = {'left': {40, 41}, 'right': {0, 40, 41}}           # each camera's own outlier views
UNSYNCHRONISED = {2, 4, 7, 12, 13, 15, 19, 22, 24, 28, 35, 37, 42, 44, 45}
CRITERIA = (cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, 200, 1e-12)


def load(name, dim):
    fs = cv2.FileStorage(os.path.join(CORNERS, name), cv2.FILE_STORAGE_READ)
    views = []
    while not fs.getNode('image_%d' % len(views)).empty():
        n = fs.getNode('image_%d' % len(views))
        views.append(np.array([n.at(k).real() for k in range(n.size())]).reshape(-1, dim))
    return views


PX = {'left': load('left.yaml', 2), 'right': load('right.yaml', 2)}
BOARD = load('object.yaml', 3)[0].reshape(-1, 1, 3)


def kd(K):
    return np.array([K[0, 0], K[1, 1], K[0, 2], K[1, 2]])


def mono(cam):
    views = [v for v in range(len(PX[cam])) if v not in DROPPED[cam]]
    rms, K, D, _, _ = cv2.fisheye.calibrate(
        [BOARD] * len(views), [PX[cam][v].reshape(-1, 1, 2) for v in views], SIZE, np.zeros((3, 3)),
        np.zeros((4, 1)), flags=cv2.fisheye.CALIB_RECOMPUTE_EXTRINSIC | cv2.fisheye.CALIB_FIX_SKEW,
        criteria=CRITERIA)
    return rms, K, D


def stereo(pairs, own, fix):
    flags = cv2.fisheye.CALIB_FIX_SKEW | cv2.fisheye.CALIB_USE_INTRINSIC_GUESS | cv2.fisheye.CALIB_RECOMPUTE_EXTRINSIC
    if fix:
        flags |= cv2.fisheye.CALIB_FIX_INTRINSIC
    (_, K1, D1), (_, K2, D2) = own['left'], own['right']
    r = cv2.fisheye.stereoCalibrate(
        [BOARD] * len(pairs), [PX['left'][v].reshape(-1, 1, 2) for v in pairs],
        [PX['right'][v].reshape(-1, 1, 2) for v in pairs], K1.copy(), D1.copy(), K2.copy(), D2.copy(), SIZE,
        flags=flags, criteria=CRITERIA)
    return r[0], r[1], r[3], np.linalg.norm(r[6])


def opencv():
    own = {c: mono(c) for c in ('left', 'right')}
    for c, (rms, K, D) in own.items():
        print('OpenCV fisheye::calibrate %-5s rms %.4f px  fx fy cx cy %s' % (c, rms, np.round(kd(K), 3)))
    usable = [v for v in range(46) if v not in DROPPED['left'] | DROPPED['right']]
    sets = [('the pairs fslab keeps', [v for v in usable if v not in UNSYNCHRONISED]),
            ('all pairs but the outlier views', usable)]
    for name, pairs in sets:
        for fix in (True, False):
            rms, K1, K2, b = stereo(pairs, own, fix)
            moved = '' if fix else '  left %s right %s' % (np.round(kd(K1) - kd(own['left'][1]), 3),
                                                            np.round(kd(K2) - kd(own['right'][1]), 3))
            print('OpenCV stereoCalibrate, %s (%d), %s: rms %.4f px, baseline %.5f m%s' % (
                name, len(pairs), 'CALIB_FIX_INTRINSIC' if fix else 'joint', rms, b, moved))


def mrcal(keep_only):
    import mrcal as mr
    work = tempfile.mkdtemp(prefix='ros46_mrcal_')
    try:
        with open(os.path.join(work, 'corners.vnl'), 'w') as f:
            f.write('# filename x y level\n')
            for cam in ('left', 'right'):
                for i, v in enumerate(PX[cam]):
                    if keep_only is None or i in keep_only:
                        f.writelines('%s-%04d.png %.4f %.4f 0\n' % (cam, i, p[0], p[1]) for p in v)
        for model in ('LENSMODEL_OPENCV8', 'LENSMODEL_SPLINED_STEREOGRAPHIC_order=3_Nx=16_Ny=10_fov_x_deg=200'):
            out = os.path.join(work, model[10:18])
            os.mkdir(out)
            subprocess.run(['mrcal-calibrate-cameras', '--corners-cache', 'corners.vnl', '--focal', '290',
                            '--imagersize', '800', '503', '--object-spacing', '0.039', '--object-width-n', '8',
                            '--object-height-n', '6', '--lensmodel', model, '--outdir', out,
                            'left-*.png', 'right-*.png'], cwd=work, check=True, capture_output=True)
            m0 = mr.cameramodel(os.path.join(out, 'camera-0.cameramodel'))
            m1 = mr.cameramodel(os.path.join(out, 'camera-1.cameramodel'))
            rt = mr.compose_rt(m1.extrinsics_rt_fromref(), m0.extrinsics_rt_toref())
            print('mrcal %s, %s: baseline %.5f m, left core %s' % (
                model.split('_')[1], 'all 46 pairs' if keep_only is None else '%d pairs' % len(keep_only),
                np.linalg.norm(rt[3:]), np.round(m0.intrinsics()[1][:4], 3)))
    finally:
        shutil.rmtree(work)


if __name__ == '__main__':
    opencv()
    if shutil.which('mrcal-calibrate-cameras') is None:
        sys.exit('mrcal not installed (apt-get install python3-mrcal mrcal): its rows skipped')
    mrcal(None)
    mrcal({v for v in range(46) if v not in DROPPED['left'] | DROPPED['right'] | UNSYNCHRONISED})
