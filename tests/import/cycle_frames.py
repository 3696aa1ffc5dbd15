#!/usr/bin/env python3
"""Writes a long `exomap bundle import frames` input from a few real RGB-D frames, for the
import memory measurement in docs/benchmarks.md: OUT/color/<i>.png and OUT/depth/<i>.<ext>
(hard links to copies of the source frames in OUT/source, cycled), OUT/trajectory.txt (a straight walk along x,
one frame per second, 0.3 m between every EVERY-th frame, so that the default keyframe
distance keeps one frame in EVERY) and OUT/camera.yaml (the kinect5 camera).

    tests/import/cycle_frames.py SOURCE OUT FRAMES EVERY

SOURCE holds color/ and depth/ with the same file stems (the real data's rgbd_frames/kinect5).
The poses do not match the images: import with --max-tilt 180 --keyframe-interval 1e9.
"""
import os
import shutil
import sys

CAMERA = """camera:
  width: 640
  height: 480
  fx: 518
  fy: 519
  cx: 325.5
  cy: 253.5
  depth_scale: 1000
  T_base_camera:
    translation: [0, 0, 0]
    rotation_xyzw: [-0.5, 0.5, -0.5, 0.5]
"""


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    source, out, frames, every = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    names = {sub: sorted(os.listdir(os.path.join(source, sub))) for sub in ("color", "depth")}
    if not names["color"] or len(names["color"]) != len(names["depth"]):
        sys.exit(source + ": needs as many images in color/ as in depth/")
    for sub in ("color", "depth"):
        os.makedirs(os.path.join(out, sub), exist_ok=True)
        os.makedirs(os.path.join(out, "source", sub), exist_ok=True)
        for name in names[sub]:
            shutil.copyfile(os.path.join(source, sub, name), os.path.join(out, "source", sub, name))
    step = 0.3 * (1 + 1e-4) / every  # EVERY steps just pass the 0.3 m keyframe distance
    with open(os.path.join(out, "trajectory.txt"), "w") as trajectory:
        for i in range(1, frames + 1):
            for sub in ("color", "depth"):
                name = names[sub][(i - 1) % len(names[sub])]
                link = os.path.join(out, sub, "%d%s" % (i, os.path.splitext(name)[1]))
                if not os.path.lexists(link):
                    os.link(os.path.join(out, "source", sub, name), link)
            trajectory.write("%d %.9f 0 0 0 0 0 1\n" % (i, (i - 1) * step))
    with open(os.path.join(out, "camera.yaml"), "w") as camera:
        camera.write(CAMERA)


if __name__ == "__main__":
    main()
