#!/usr/bin/python3
"""mrcal itself for mrcal_format_test (python3-mrcal, Debian's).

  mrcal_peer.py project MODEL DIRECTIONS OUT
      projects each line "x y z" of DIRECTIONS through MODEL (mrcal.cameramodel,
      mrcal.project) and writes "u v" lines to OUT, then a last line with the model's
      rt_cam_ref (extrinsics_rt_fromref).
  mrcal_peer.py write OUT LENSMODEL WIDTH HEIGHT I0 I1 ... [--rt R0 R1 R2 T0 T1 T2]
      writes a .cameramodel as mrcal writes it.
"""
import sys

import mrcal
import numpy as np


def main(argv):
    if argv[1] == "project":
        model = mrcal.cameramodel(argv[2])
        dirs = np.loadtxt(argv[3], ndmin=2)
        lensmodel, intrinsics = model.intrinsics()
        q = mrcal.project(dirs, lensmodel, intrinsics)
        with open(argv[4], "w") as out:
            for u, v in q:
                out.write("%.17g %.17g\n" % (u, v))
            out.write(" ".join("%.17g" % x for x in model.extrinsics_rt_fromref()) + "\n")
        return 0
    if argv[1] == "write":
        rest = argv[6:]
        rt = np.zeros(6)
        if "--rt" in rest:
            at = rest.index("--rt")
            rt = np.array([float(x) for x in rest[at + 1:at + 7]])
            rest = rest[:at]
        model = mrcal.cameramodel(intrinsics=(argv[3], np.array([float(x) for x in rest])),
                                  imagersize=(int(argv[4]), int(argv[5])), extrinsics_rt_fromref=rt)
        model.write(argv[2])
        return 0
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
