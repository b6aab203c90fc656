#!/usr/bin/python3
"""Checks that an rviz screenshot shows the landmark markers: enough pixels whose hue is that of
a saturated landmark colour. Arguments: the PNG and `rostopic echo -p` of one MarkerArray.
With --landmarks-only RVIZ: prints that rviz config with every display but Grid and Landmarks
switched off."""
import colorsys
import csv
import sys

import matplotlib.image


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


def main(png, markers):
    hues = marker_hues(markers)
    if not hues:
        sys.exit("no saturated landmark colour in the published markers")
    image = matplotlib.image.imread(png)
    matching = 0
    for row in image[::2]:
        for pixel in row[::2]:
            h, s, v = colorsys.rgb_to_hsv(*pixel[:3])
            if s > 0.3 and v > 0.2 and min(min(abs(h - m), 1 - abs(h - m)) for m in hues) < 0.04:
                matching += 1
    print("rviz screenshot: %d sampled pixels in the colours of %d landmarks" % (matching, len(hues)))
    if matching < 200:
        sys.exit("the landmarks are not visible in the rviz screenshot")


def landmarks_only(path):
    keep = ("rviz/Grid", "rviz/MarkerArray")
    current = None
    for line in open(path):
        stripped = line.strip()
        if stripped.startswith("- Class:"):
            current = stripped.split(":", 1)[1].strip()
        display_field = line.startswith("      Enabled:")  # a field of a display, not global
        if display_field and stripped == "Enabled: true" and current not in keep:
            line = line.replace("true", "false")
        sys.stdout.write(line)


if __name__ == "__main__":
    if sys.argv[1] == "--landmarks-only":
        landmarks_only(sys.argv[2])
    else:
        main(sys.argv[1], sys.argv[2])
