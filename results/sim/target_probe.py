"""Target-region flow of saved sim pairs (dump_target_frames.py) for torch checkpoints and DIS, at the daemon's
480x352 work frame, full frame and 2x2 chunks: python results/sim/target_probe.py PAIRS.npz CHECKPOINT..."""
import sys
import numpy as np, cv2, torch
from efn_pilot.model.train import load_network
from efn_pilot.sim.trials import target_flow
d = np.load(sys.argv[1])
W, H = 480, 352
def up(img): return cv2.resize(img, (W, H), interpolation=cv2.INTER_LINEAR)
def stats(flows):
    r = [target_flow(f, g, None, m) for f, g, m in zip(flows, d["gt"], d["mask"])]
    r = [x for x in r if x is not None]
    ratio = [x.motion_ratio for x in r]
    return (f"EPE {np.mean([x.epe_px for x in r]):.2f} px  ratio mean {np.mean(ratio):.2f} median {np.median(ratio):.2f}"
            f"  (n {len(r)}, cells {np.mean([x.cells for x in r]):.0f})")
true = [np.hypot(*(g[m].mean(0) - np.median(g[~m], 0))) for g, m in zip(d["gt"], d["mask"])]
print("pairs", len(true), "true target motion px (camera): median", np.round(np.median(true), 1),
      "mask px: median", int(np.median([m.sum() for m in d["mask"]])))
dis = cv2.DISOpticalFlow_create(cv2.DISOPTICAL_FLOW_PRESET_MEDIUM)
fl = []
for a, b in zip(d["img1"], d["img2"]):
    f = dis.calc(cv2.cvtColor(up(a), cv2.COLOR_BGR2GRAY), cv2.cvtColor(up(b), cv2.COLOR_BGR2GRAY), None)
    fl.append(cv2.resize(f, (240, 176), interpolation=cv2.INTER_AREA) / 2)
print("DIS medium      ", stats(fl))
for ck in sys.argv[2:]:
    net, _ = load_network(ck); net.eval()
    for mode in ("full", "2x2"):
        fl = []
        for a, b in zip(d["img1"], d["img2"]):
            x = torch.from_numpy(np.concatenate([up(a), up(b)], -1).astype(np.float32)).permute(2, 0, 1)[None]
            with torch.no_grad():
                if mode == "full":
                    f = net(x)[-1][0, :2]
                else:
                    f = torch.zeros(2, H, W)
                    for i in range(2):
                        for j in range(2):
                            f[:, i*H//2:(i+1)*H//2, j*W//2:(j+1)*W//2] = net(x[..., i*H//2:(i+1)*H//2, j*W//2:(j+1)*W//2])[-1][0, :2]
            f = f.permute(1, 2, 0).numpy()
            fl.append(cv2.resize(f, (240, 176), interpolation=cv2.INTER_AREA) / 2)
        print(f"{ck.split('/')[-2]:>10} {mode:>4} ", stats(fl))
