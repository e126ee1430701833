"""Seeded, streaming FlyingChairs-style pair generator with exact flow (numpy/OpenCV, no torch).

A textured background and several textured foreground shapes, each moved by its own random affine map;
the flow of a pixel in frame 1 is the motion of the topmost layer there, so occlusions are exact.
"""
from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from .textures import TextureBank, flat_texture


@dataclass(frozen=True)
class GeneratorParams:
    """Motion and appearance ranges; px are at the generated resolution."""

    max_fg_shift_px: float = 40.0  # foreground translation magnitude cap
    max_bg_shift_px: float = 15.0  # background translation magnitude cap
    max_fg_rot_deg: float = 15.0
    max_bg_rot_deg: float = 4.0
    max_fg_scale: float = 0.12  # relative zoom between frames
    max_bg_scale: float = 0.06
    min_objects: int = 2
    max_objects: int = 8
    noise_max: float = 4.0  # gaussian noise sigma, 0-255 units
    photometric: float = 0.08  # brightness/contrast change between frames (fraction)
    large_shift_fraction: float = 0.0  # share of layers whose translation is drawn from the large-motion tail
    max_large_shift_px: float = 0.0  # that tail: magnitude uniform between the layer's cap and this
    clean_fraction: float = 0.0  # share of pairs with no blur, no noise and no brightness/contrast change (0-1)
    thin_fraction: float = 0.0  # share of foreground objects drawn as thin structures (_thin_mask) (0-1)
    object_flat_fraction: float = 0.0  # share of foreground objects with a textureless surface (flat_texture) (0-1)
    small_object_fraction: float = 0.0  # share of foreground objects drawn small (SMALL_OBJECT_SIZE) (0-1)


# a small object's patch side as a fraction of min(h, w) * 1.5 (the regular objects': 0.15-0.7): 17-49 px at 192 px,
# silhouettes of about 5-50 px. Why: a thrown box 10-16 px wide moving 9 px per frame in the 240x176 dodge camera
# (20-32 px moving 17-18 px in the 480x352 work frame) kept 0.25 of its motion in the fp32 network's flow and 0.54 in
# DIS medium's (sim dodge seed 45, 12 pairs); objects that small were ~5% of the generated ones
SMALL_OBJECT_SIZE = (0.06, 0.17)


@dataclass
class FlowPair:
    """img1, img2 (H,W,3) u8 BGR; flow (H,W,2) float32 px from img1 to img2; valid (H,W) bool or None."""

    img1: np.ndarray
    img2: np.ndarray
    flow: np.ndarray
    valid: np.ndarray | None = None


def _affine_about(cx: float, cy: float, angle_deg: float, scale: float, tx: float, ty: float) -> np.ndarray:
    """2x3 map: rotate/scale about (cx,cy) then translate by (tx,ty)."""
    m = cv2.getRotationMatrix2D((cx, cy), angle_deg, scale)
    m[:, 2] += (tx, ty)
    return m


def _compose(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """2x3 maps: returns a after b (a @ b)."""
    a3 = np.vstack([a, [0, 0, 1]])
    b3 = np.vstack([b, [0, 0, 1]])
    return (a3 @ b3)[:2]


def _heavy_tail_shift(rng: np.random.Generator, cap: float, p: GeneratorParams | None = None) -> tuple[float, float]:
    """Random direction, magnitude mostly small with a long tail (like FlyingChairs), capped.

    With p.large_shift_fraction > 0, that share of draws instead takes a magnitude uniform in
    [cap, p.max_large_shift_px]: FlyingChairs moves whole backgrounds 20-40 px and chairs up to ~110 px, which
    the capped tail never showed (dev pixels over 40 px had an error about as large as their motion). The extra
    random number is drawn only when the tail is on, so streams without it are unchanged.
    """
    if p is not None and p.large_shift_fraction > 0 and p.max_large_shift_px > cap \
            and rng.random() < p.large_shift_fraction:
        mag = rng.uniform(cap, p.max_large_shift_px)
    else:
        mag = min(cap, abs(rng.standard_normal()) * cap * rng.choice([0.15, 0.35, 0.6]))
    ang = rng.uniform(0, 2 * np.pi)
    return mag * np.cos(ang), mag * np.sin(ang)


def _random_mask(rng: np.random.Generator, size: int) -> np.ndarray:
    """(size,size) float32 0/1 silhouette: ellipse, polygon, or a blob; always touches the centre."""
    m = np.zeros((size, size), np.uint8)
    c = size // 2
    kind = rng.integers(0, 3)
    if kind == 0:
        axes = (int(rng.uniform(0.2, 0.48) * size), int(rng.uniform(0.2, 0.48) * size))
        cv2.ellipse(m, (c, c), axes, rng.uniform(0, 180), 0, 360, 255, -1, cv2.LINE_AA)
    elif kind == 1:
        n = int(rng.integers(4, 12))
        ang = np.sort(rng.uniform(0, 2 * np.pi, n))
        rad = size * rng.uniform(0.15, 0.48, n)
        pts = np.stack([c + rad * np.cos(ang), c + rad * np.sin(ang)], 1).astype(np.int32)
        cv2.fillPoly(m, [pts], 255, cv2.LINE_AA)
    else:
        noise = rng.standard_normal((size // 8 + 1, size // 8 + 1)).astype(np.float32)
        noise = cv2.resize(noise, (size, size), interpolation=cv2.INTER_CUBIC)
        yy, xx = np.mgrid[0:size, 0:size]
        radial = 1.0 - np.hypot(yy - c, xx - c) / (0.5 * size)
        m = ((noise * 0.6 + radial * 2.0) > 0.8).astype(np.uint8) * 255
    return m.astype(np.float32) / 255.0


def _thin_mask(rng: np.random.Generator, size: int) -> np.ndarray:
    """(size,size) float32 0/1 silhouette made of thin bars: a chair-like frame or a tangle of branches/wires.

    Why: FlyingChairs' chairs stand on legs a few px wide and most of the network's dev error on them sits on
    those legs and on the fast chairs, while the ellipse/polygon/blob silhouettes are all compact; a drone meets
    the same shapes as poles, wires and branches. Bars are 2 px to 8% of the patch wide; one always crosses the
    centre, like _random_mask's shapes.
    """
    m = np.zeros((size, size), np.uint8)
    c = size / 2
    bar = lambda: max(2, int(round(rng.uniform(0.02, 0.08) * size)))  # noqa: E731
    if rng.random() < 0.5:  # chair-like: a seat slab, legs down from its corners, sometimes a back
        sw, sh = rng.uniform(0.25, 0.5) * size, rng.uniform(0.05, 0.15) * size
        x0, y0 = c - sw / 2, c - sh / 2
        cv2.rectangle(m, (int(x0), int(y0)), (int(x0 + sw), int(y0 + sh)), 255, -1, cv2.LINE_AA)
        leg = rng.uniform(0.2, 0.45) * size
        for lx in (x0, x0 + sw) if rng.random() < 0.5 else (x0, x0 + sw / 3, x0 + 2 * sw / 3, x0 + sw):
            splay = rng.uniform(-0.1, 0.1) * size
            cv2.line(m, (int(lx), int(y0 + sh)), (int(lx + splay), int(y0 + sh + leg)), 255, bar(), cv2.LINE_AA)
        if rng.random() < 0.7:
            top = y0 - rng.uniform(0.2, 0.45) * size
            t = bar()
            cv2.line(m, (int(x0), int(y0)), (int(x0), int(top)), 255, t, cv2.LINE_AA)
            cv2.line(m, (int(x0 + sw), int(y0)), (int(x0 + sw), int(top)), 255, t, cv2.LINE_AA)
            cv2.line(m, (int(x0), int(top)), (int(x0 + sw), int(top)), 255, bar(), cv2.LINE_AA)
    else:  # branches or wires: straight bars, the first through the centre, the rest off it
        for i in range(int(rng.integers(2, 7))):
            mid = (c, c) if i == 0 else tuple(rng.uniform(0.15, 0.85, 2) * size)
            ang, half = rng.uniform(0, np.pi), rng.uniform(0.2, 0.5) * size
            d = np.array([np.cos(ang), np.sin(ang)]) * half
            p0, p1 = np.array(mid) - d, np.array(mid) + d
            cv2.line(m, (int(p0[0]), int(p0[1])), (int(p1[0]), int(p1[1])), 255, bar(), cv2.LINE_AA)
    return m.astype(np.float32) / 255.0


def _warp(img: np.ndarray, m: np.ndarray, w: int, h: int, border: int) -> np.ndarray:
    return cv2.warpAffine(img, m, (w, h), flags=cv2.INTER_LINEAR, borderMode=border)


def _footprint(m: np.ndarray, size: int, w: int, h: int) -> tuple[int, int, int, int] | None:
    """(x0, y0, x1, y1) px: the frame box that the (size,size) patch placed by m can touch (1 px margin for the
    bilinear taps), clipped to the frame; None when it misses the frame. Warping only this box instead of the
    whole frame made a 256x320 pair ~1.5x cheaper (52 -> 34 ms: most layers cover a small part of the frame)."""
    corners = np.array([[0, 0, 1], [size, 0, 1], [0, size, 1], [size, size, 1]], np.float64) @ m.T
    x0, y0 = np.floor(corners.min(0)).astype(int) - 1
    x1, y1 = np.ceil(corners.max(0)).astype(int) + 2
    x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)
    return (int(x0), int(y0), int(x1), int(y1)) if x1 > x0 and y1 > y0 else None


def _warp_box(img: np.ndarray, m: np.ndarray, box: tuple[int, int, int, int], border: int) -> np.ndarray:
    """img placed by m, cut to box: the same pixels as the full-frame warp there."""
    x0, y0, x1, y1 = box
    mb = m.copy()
    mb[:, 2] -= (x0, y0)
    return _warp(img, mb, x1 - x0, y1 - y0, border)


def _layer_flow(m: np.ndarray, xx: np.ndarray, yy: np.ndarray) -> np.ndarray:
    """(H,W,2) flow of the 2x3 motion m applied to frame-1 coordinates."""
    fx = (m[0, 0] - 1) * xx + m[0, 1] * yy + m[0, 2]
    fy = m[1, 0] * xx + (m[1, 1] - 1) * yy + m[1, 2]
    return np.stack([fx, fy], -1)


def _photometric(rng: np.random.Generator, img: np.ndarray, p: GeneratorParams, noise: float) -> np.ndarray:
    gain = 1.0 + rng.uniform(-p.photometric, p.photometric)
    bias = rng.uniform(-p.photometric, p.photometric) * 255 * 0.5
    out = img * gain + bias
    if noise > 0:
        out = out + rng.standard_normal(out.shape, dtype=np.float32) * np.float32(noise)
    return np.clip(out, 0, 255).astype(np.uint8)


def generate_pair(
    rng: np.random.Generator, bank: TextureBank, height: int, width: int, params: GeneratorParams = GeneratorParams()
) -> FlowPair:
    """One FlyingChairs-style pair (H,W) with exact dense flow."""
    p = params
    h, w = height, width
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    # background: the texture placed by a random similarity, then moved by a small camera-like motion
    tex = bank.draw()
    ts = tex.shape[0]
    place = _affine_about(ts / 2, ts / 2, rng.uniform(0, 360), rng.uniform(0.8, 1.6), w / 2 - ts / 2, h / 2 - ts / 2)
    bx, by = _heavy_tail_shift(rng, p.max_bg_shift_px, p)
    motion = _affine_about(
        w / 2, h / 2, rng.uniform(-p.max_bg_rot_deg, p.max_bg_rot_deg),
        1 + rng.uniform(-p.max_bg_scale, p.max_bg_scale), bx, by,
    )
    f1 = _warp(tex, place, w, h, cv2.BORDER_REFLECT).astype(np.float32)
    f2 = _warp(tex, _compose(motion, place), w, h, cv2.BORDER_REFLECT).astype(np.float32)
    flow = _layer_flow(motion, xx, yy)
    n_obj = int(rng.integers(p.min_objects, p.max_objects + 1))
    for _ in range(n_obj):
        # a flat object only when the share is on, so streams without it are unchanged
        flat = p.object_flat_fraction > 0 and rng.random() < p.object_flat_fraction
        tex = flat_texture(rng, bank.size) if flat else bank.draw()
        # a small draw only when the share is on, so streams without it are unchanged
        small = p.small_object_fraction > 0 and rng.random() < p.small_object_fraction
        size = int(rng.uniform(*(SMALL_OBJECT_SIZE if small else (0.15, 0.7))) * min(h, w) * 1.5)
        size = max(16, min(size, tex.shape[0]))
        ox, oy = rng.integers(0, tex.shape[0] - size + 1, 2)
        patch = tex[oy : oy + size, ox : ox + size]
        # thin draw only when the share is on, so streams without it are unchanged
        thin = p.thin_fraction > 0 and rng.random() < p.thin_fraction
        mask = _thin_mask(rng, size) if thin else _random_mask(rng, size)
        cx, cy = rng.uniform(-0.1, 1.1) * w, rng.uniform(-0.1, 1.1) * h
        place = _affine_about(size / 2, size / 2, rng.uniform(0, 360), rng.uniform(0.6, 1.3), cx - size / 2, cy - size / 2)
        tx, ty = _heavy_tail_shift(rng, p.max_fg_shift_px, p)
        motion = _affine_about(
            cx, cy, rng.uniform(-p.max_fg_rot_deg, p.max_fg_rot_deg),
            1 + rng.uniform(-p.max_fg_scale, p.max_fg_scale), tx, ty,
        )
        box1 = _footprint(place, size, w, h)
        if box1 is None:
            continue
        a1 = _warp_box(mask, place, box1, cv2.BORDER_CONSTANT)
        if a1.max() < 0.5:
            continue
        x0, y0, x1, y1 = box1
        c1 = _warp_box(patch, place, box1, cv2.BORDER_REFLECT).astype(np.float32)
        f1[y0:y1, x0:x1] = f1[y0:y1, x0:x1] * (1 - a1[..., None]) + c1 * a1[..., None]
        place2 = _compose(motion, place)
        box2 = _footprint(place2, size, w, h)
        if box2 is not None:
            a2 = _warp_box(mask, place2, box2, cv2.BORDER_CONSTANT)
            c2 = _warp_box(patch, place2, box2, cv2.BORDER_REFLECT).astype(np.float32)
            u0, v0, u1, v1 = box2
            f2[v0:v1, u0:u1] = f2[v0:v1, u0:u1] * (1 - a2[..., None]) + c2 * a2[..., None]
        on = a1 > 0.5
        px, py = xx[y0:y1, x0:x1][on], yy[y0:y1, x0:x1][on]
        flow[y0:y1, x0:x1][on] = np.stack([(motion[0, 0] - 1) * px + motion[0, 1] * py + motion[0, 2],
                                           motion[1, 0] * px + (motion[1, 1] - 1) * py + motion[1, 2]], -1)
    # clean pairs: drawn only when the share is on, so streams without it are unchanged
    if p.clean_fraction > 0 and rng.random() < p.clean_fraction:
        return FlowPair(np.clip(f1, 0, 255).astype(np.uint8), np.clip(f2, 0, 255).astype(np.uint8),
                        flow.astype(np.float32))
    if rng.random() < 0.2:
        k = int(rng.choice([3, 5]))
        f1 = cv2.GaussianBlur(f1, (k, k), 0)
        f2 = cv2.GaussianBlur(f2, (k, k), 0)
    noise = rng.uniform(0, p.noise_max)
    return FlowPair(_photometric(rng, f1, p, noise), _photometric(rng, f2, p, noise), flow.astype(np.float32))
