"""Picture of teacher-labelled video pairs: frame 1 | teacher flow (colour wheel) | kept pixels (white).

Usage, from the repository root, after `efn-pilot train --config params/train.yaml --build-video-cache N`:
    python results/train/video_pairs_picture.py runs/video-cache results/train/video-pairs.jpg
"""
from __future__ import annotations

import sys

import cv2
import numpy as np

from efn_pilot.flow import flow_to_colour
from efn_pilot.model.parallax_cache import cache_sizes, load_cache
from efn_pilot.model.video_pairs import VIDEO_PREFIX


def main(cache_dir: str, out_png: str, rows: int = 4) -> None:
    h, w = cache_sizes(cache_dir, VIDEO_PREFIX)[-1]
    cache = load_cache(cache_dir, h, w, verbose=False, prefix=VIDEO_PREFIX)
    picks = np.linspace(0, len(cache) - 1, rows).astype(int)
    tiles = []
    for k in picks:
        flow = cache.flow[k].astype(np.float32)
        mask = np.repeat(cache.valid[k][..., None].astype(np.uint8) * 255, 3, axis=2)
        tiles.append(np.concatenate([cache.img1[k], flow_to_colour(flow), mask], axis=1))
    cv2.imwrite(out_png, np.concatenate(tiles, axis=0), [cv2.IMWRITE_JPEG_QUALITY, 85])


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
