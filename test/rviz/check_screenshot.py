#!/usr/bin/python3
"""The rviz screenshot test's two halves.

  check_screenshot.py --view VIEW RVIZ   prints the rviz config RVIZ for VIEW: "full" (as it is),
                                         or "no_clusters", "no_landmarks", "no_path" (that display
                                         switched off); every view renders at 5 Hz to spare the CPU.
  check_screenshot.py --drawn DIR        exits 0 when every DIR/<view>.png shows more than one colour
  check_screenshot.py --check DIR        checks DIR/full.png against DIR/no_<layer>.png: each layer
                                         must change at least MIN_PIXELS pixels of the full view,
                                         and the changed pixels must be in the layer's colours
                                         (the landmarks' published colours, the path's white,
                                         the clusters' saturated palette)."""
import colorsys
import csv
import os
import sys

import matplotlib.image
import numpy

LAYERS = {"clusters": "Clusters", "landmarks": "Landmarks", "path": "Path"}
MIN_PIXELS = 300   # of 1280 x 800: a handful of landmarks, a path line, a frame's clusters
CHANGED = 0.15     # largest channel difference (0..1) that counts as a changed pixel


def view(name, path):
    """The config with the display of `name` ("no_clusters", ...) switched off."""
    off = LAYERS[name[3:]] if name.startswith("no_") else None
    block = []  # the lines of one display ("    - Class: ..." and its fields)

    def flush():
        shown = "      Name: %s\n" % off not in block
        for line in block:
            if not shown and line.strip() in ("Enabled: true", "Value: true") and \
                    (line.startswith("      Enabled:") or line.startswith("      Value:")):
                line = line.replace("true", "false")
            sys.stdout.write(line)
        block.clear()

    for line in open(path):
        if line.startswith("    - Class:") or not line.startswith("      "):
            flush()
        if line.startswith("    Frame Rate:"):
            line = "    Frame Rate: 5\n"
        block.append(line)
    flush()


def marker_hues(path):
    """Hues of the saturated SPHERE markers (colour fields of `rostopic echo -p` output)."""
    with open(path) as f:
        row = next(csv.DictReader(f))
    hues = []
    for i in range(100000):
        key = "field.markers%d" % i
        if key + ".type" not in row:
            break
        if int(row[key + ".type"]) != 2:  # SPHERE
            continue
        rgb = [float(row[key + ".color." + c]) for c in "rgb"]
        h, s, _ = colorsys.rgb_to_hsv(*rgb)
        if s > 0.4:
            hues.append(h)
    return hues


def hsv(rgb):
    v = rgb.max(axis=-1)
    c = v - rgb.min(axis=-1)
    s = numpy.where(v > 0, c / numpy.maximum(v, 1e-9), 0.0)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    safe = numpy.maximum(c, 1e-9)
    h = numpy.where(v == r, ((g - b) / safe) % 6, numpy.where(v == g, (b - r) / safe + 2,
                                                              (r - g) / safe + 4)) / 6.0
    return h, s, v


def in_colours(layer, pixels, hues):
    """Which pixels of `pixels` are in the colours of `layer`."""
    h, s, v = hsv(pixels)
    if layer == "path":  # white
        return pixels.min(axis=-1) > 0.75
    if layer == "clusters":
        return (s > 0.3) & (v > 0.2)
    near = numpy.zeros(h.shape, dtype=bool)
    for m in hues:
        d = numpy.abs(h - m)
        near |= numpy.minimum(d, 1 - d) < 0.05
    return near & (s > 0.25) & (v > 0.15)


def image(folder, view):
    """The screenshot as height x width x 3 floats (a flat one is saved as grey levels)."""
    pixels = matplotlib.image.imread(os.path.join(folder, view + ".png"))
    return numpy.dstack([pixels] * 3) if pixels.ndim == 2 else pixels[..., :3]


def drawn(folder):
    views = ["full"] + ["no_" + layer for layer in LAYERS]
    flat = [v for v in views if numpy.ptp(image(folder, v)) == 0]
    if flat:
        sys.exit("not drawn yet: " + ", ".join(flat))


def check(folder):
    full = image(folder, "full")
    hues = marker_hues(os.path.join(folder, "markers.txt"))
    if not hues:
        sys.exit("no saturated landmark colour in the published markers")
    failed = []
    for layer in LAYERS:
        without = image(folder, "no_" + layer)
        changed = numpy.abs(full - without).max(axis=-1) > CHANGED
        visible = int((changed & in_colours(layer, full, hues)).sum())
        print("rviz screenshot: %s change %d pixels of the full view, %d of them in its colours"
              % (layer, int(changed.sum()), visible))
        if visible < MIN_PIXELS:
            failed.append(layer)
    if failed:
        sys.exit("not visible in the rviz view: " + ", ".join(failed))


if __name__ == "__main__":
    if sys.argv[1] == "--view":
        view(sys.argv[2], sys.argv[3])
    elif sys.argv[1] == "--drawn":
        drawn(sys.argv[2])
    elif sys.argv[1] == "--check":
        check(sys.argv[2])
    else:
        sys.exit(__doc__)
