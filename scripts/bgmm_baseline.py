#!/usr/bin/python3
"""Peer baseline for the sampler's clustering quality on the labelled mOSD scenes.

For each PCD: 3 cm voxel grid (centroid, mean colour, majority label per voxel), keep the voxels
whose majority label is an object (>= 20, object = label // 10), then scikit-learn's
BayesianGaussianMixture (Dirichlet-process prior, full covariance, 30 components) on the
standardised features x, y, z, r, g, b. Prints one JSON line per scene (ARI, homogeneity,
completeness, clusters, points, seconds) and the means.

Usage: scripts/bgmm_baseline.py [--leaf 0.03] FILE.pcd ...
"""
import argparse
import json
import struct
import sys
import time

import numpy as np
from sklearn.metrics import adjusted_rand_score, homogeneity_completeness_v_measure
from sklearn.mixture import BayesianGaussianMixture
from sklearn.preprocessing import StandardScaler


def lzf_decompress(data, size):
    """LZF (liblzf) decompression, as used by PCD binary_compressed."""
    out = bytearray(size)
    i = o = 0
    n = len(data)
    while i < n:
        ctrl = data[i]
        i += 1
        if ctrl < 32:
            run = ctrl + 1
            out[o:o + run] = data[i:i + run]
            i += run
            o += run
            continue
        length = ctrl >> 5
        if length == 7:
            length += data[i]
            i += 1
        ref = o - ((ctrl & 0x1F) << 8) - data[i] - 1
        i += 1
        length += 2
        if ref + length <= o:
            out[o:o + length] = out[ref:ref + length]
            o += length
        else:
            for _ in range(length):
                out[o] = out[ref]
                o += 1
                ref += 1
    return bytes(out)


def read_pcd(path):
    """Fields of a PCD file as a dict of numpy arrays (ascii, binary, binary_compressed)."""
    with open(path, "rb") as f:
        header = {}
        while True:
            line = f.readline().decode("ascii").strip()
            if not line or line.startswith("#"):
                continue
            key, *values = line.split()
            header[key] = values
            if key == "DATA":
                break
        body = f.read()
    names = header["FIELDS"]
    types = {("F", "4"): "<f4", ("U", "4"): "<u4", ("I", "4"): "<i4", ("F", "8"): "<f8"}
    dtypes = [types[(t, s)] for t, s in zip(header["TYPE"], header["SIZE"])]
    count = int(header["POINTS"][0])
    mode = header["DATA"][0]
    if mode == "binary_compressed":
        packed, unpacked = struct.unpack("<II", body[:8])
        raw = lzf_decompress(body[8:8 + packed], unpacked)
        fields, offset = {}, 0
        for name, dt in zip(names, dtypes):
            width = np.dtype(dt).itemsize * count
            fields[name] = np.frombuffer(raw[offset:offset + width], dtype=dt)
            offset += width
        return fields
    if mode == "binary":
        rec = np.frombuffer(body[:count * sum(np.dtype(d).itemsize for d in dtypes)],
                            dtype=list(zip(names, dtypes)))
        return {name: rec[name] for name in names}
    table = np.loadtxt(body.decode("ascii").splitlines(), ndmin=2)
    return {name: table[:, j].astype(dt) for j, (name, dt) in enumerate(zip(names, dtypes))}


def object_voxels(path, leaf):
    """Centroids, mean colours (0-255) and object labels of the object voxels of a scene."""
    f = read_pcd(path)
    xyz = np.stack([f["x"], f["y"], f["z"]], axis=1).astype(np.float64)
    ok = np.isfinite(xyz).all(axis=1)
    xyz, labels = xyz[ok], f["label"][ok].astype(np.int64)
    rgba = f["rgba"][ok]
    rgb = np.stack([(rgba >> 16) & 255, (rgba >> 8) & 255, rgba & 255], axis=1).astype(np.float64)
    keys = np.floor(xyz / leaf).astype(np.int64)
    _, voxel, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    voxel = voxel.ravel()
    n_vox = counts.size
    centroid = np.zeros((n_vox, 3))
    colour = np.zeros((n_vox, 3))
    np.add.at(centroid, voxel, xyz)
    np.add.at(colour, voxel, rgb)
    centroid /= counts[:, None]
    colour /= counts[:, None]
    # Majority label per voxel.
    pairs, pair_counts = np.unique(np.stack([voxel, labels], axis=1), axis=0, return_counts=True)
    order = np.lexsort((-pair_counts, pairs[:, 0]))
    first = np.unique(pairs[order, 0], return_index=True)[1]
    majority = pairs[order][first, 1]
    keep = majority >= 20
    return centroid[keep], colour[keep], majority[keep] // 10


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("pcd", nargs="+")
    parser.add_argument("--leaf", type=float, default=0.03, help="voxel edge, m")
    args = parser.parse_args()
    rows = []
    for path in args.pcd:
        xyz, rgb, truth = object_voxels(path, args.leaf)
        features = StandardScaler().fit_transform(np.hstack([xyz, rgb / 255.0]))
        start = time.perf_counter()
        model = BayesianGaussianMixture(
            n_components=30, covariance_type="full",
            weight_concentration_prior_type="dirichlet_process", random_state=0, max_iter=500)
        predicted = model.fit_predict(features)
        seconds = time.perf_counter() - start
        homogeneity, completeness, _ = homogeneity_completeness_v_measure(truth, predicted)
        row = {"scene": path.rsplit("/", 1)[-1], "points": int(truth.size),
               "objects": int(np.unique(truth).size), "clusters": int(np.unique(predicted).size),
               "ari": adjusted_rand_score(truth, predicted), "homogeneity": homogeneity,
               "completeness": completeness, "s": seconds}
        rows.append(row)
        print(json.dumps(row))
    means = {k: float(np.mean([r[k] for r in rows]))
             for k in ("ari", "homogeneity", "completeness", "clusters", "points", "s")}
    print(json.dumps({"mean": means}))


if __name__ == "__main__":
    sys.exit(main())
