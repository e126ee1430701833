"""Dev diagnostic (session 39): a second hypothesis per chunk, the next phase-correlation peak away from the applied shift, run as a second 2x2 batch and fused per pixel (photometric residual, predicted uncertainty, both, ground-truth oracle). Usage: python results/eval/prealign_second_peak_probe.py (int8 ONNX, flow-dev)."""
import numpy as np, cv2
from pathlib import Path
from efn_pilot.backends import make_backend
from efn_pilot.chunker import ChunkLayout
from efn_pilot.estimator import FlowEstimator
from efn_pilot.prealign import PreAlignment
from efn_pilot.model.datasets import detect_datasets
from efn_pilot.flow import endpoint_error

def surface(a, b, win):
    A = np.fft.fft2(a * win); B = np.fft.fft2(b * win)
    R = np.conj(A) * B; R /= np.maximum(np.abs(R), 1e-9)
    return np.real(np.fft.ifft2(R))

def second_peak(a, b, win, primary, k, excl=6):
    r = surface(a, b, win); h, w = r.shape
    yy, xx = np.mgrid[0:h, 0:w]; dy = (yy + h // 2) % h - h // 2; dx = (xx + w // 2) % w - w // 2
    px, py = primary[0] / k, primary[1] / k
    r = r.copy(); r[np.hypot(dx - px, dy - py) < excl] = -1
    i = np.argmax(r); return np.array([dx.flat[i] * k, dy.flat[i] * k]), r.flat[i]

def warp_err(g1, g2, f):
    h, w = g1.shape; x, y = np.meshgrid(np.arange(w, dtype=np.float32), np.arange(h, dtype=np.float32))
    w2 = cv2.remap(g2, x + f[..., 0], y + f[..., 1], cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    return cv2.GaussianBlur(np.abs(g1 - w2), (0, 0), 2.0)

be = make_backend("onnx", "models/edgeflownet-int8.onnx", 2)
lay = ChunkLayout.parse("2x2", 0)
al = FlowEstimator(be, lay, None, prealign=PreAlignment())
for name in ["FlyingChairs", "Middlebury", "Yosemite"]:
    ds = [d for d in detect_datasets(Path("../shared/data/flow-dev")) if d.name == name][0]
    acc = np.zeros(5)
    for s in ds.samples:
        p = s.load()
        fA, uA = al.estimate(p.img1, p.img2)
        chunker = al.chunker_for(*p.img1.shape[:2])
        prim = al.last_shifts if al.last_shifts is not None else np.zeros((4, 2), np.int32)
        k = 2
        g1 = cv2.resize(cv2.cvtColor(p.img1, cv2.COLOR_BGR2GRAY), None, fx=0.5, fy=0.5, interpolation=cv2.INTER_AREA).astype(np.float32)
        g2 = cv2.resize(cv2.cvtColor(p.img2, cv2.COLOR_BGR2GRAY), None, fx=0.5, fy=0.5, interpolation=cv2.INTER_AREA).astype(np.float32)
        sec = np.zeros_like(prim); resp = []
        for i, (ys, xs) in enumerate(chunker.windows):
            a = g1[ys.start // k:ys.stop // k, xs.start // k:xs.stop // k]; b = g2[ys.start // k:ys.stop // k, xs.start // k:xs.stop // k]
            win = cv2.createHanningWindow((a.shape[1], a.shape[0]), cv2.CV_32F)
            s2, r2 = second_peak(a, b, win, prim[i], k); sec[i] = s2; resp.append(r2)
        orig = al._shift_estimator.shifts
        al._shift_estimator.shifts = lambda *a_, **k_: sec.copy()
        fB, uB = al.estimate(p.img1, p.img2)
        al._shift_estimator.shifts = orig
        G1 = cv2.cvtColor(p.img1, cv2.COLOR_BGR2GRAY).astype(np.float32); G2 = cv2.cvtColor(p.img2, cv2.COLOR_BGR2GRAY).astype(np.float32)
        eA, eB = warp_err(G1, G2, fA), warp_err(G1, G2, fB)
        sA, sB = np.linalg.norm(uA, axis=2), np.linalg.norm(uB, axis=2)
        gtA = np.linalg.norm(fA - p.flow, axis=2); gtB = np.linalg.norm(fB - p.flow, axis=2)
        photo = np.where((eB < eA * 0.8)[..., None], fB, fA)
        unc = np.where((sB < sA * 0.8)[..., None], fB, fA)
        both = np.where(((eB < eA * 0.8) & (sB < sA))[..., None], fB, fA)
        orac = np.where((gtB < gtA)[..., None], fB, fA)
        r = [endpoint_error(f, p.flow, p.valid) for f in (fA, photo, unc, both, orac)]
        acc += r
        print(f"{s.id}: align {r[0]:.3f} photo {r[1]:.3f} unc {r[2]:.3f} both {r[3]:.3f} oracle {r[4]:.3f}  sec {sec.tolist()} resp {np.round(resp,3).tolist()}")
    print(name, "MEAN align %.3f photo %.3f unc %.3f both %.3f oracle %.3f" % tuple(acc / len(ds.samples)))
