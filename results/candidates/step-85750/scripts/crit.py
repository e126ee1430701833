# Diagnostic for results/candidates/step-85750/README.md; run from the repository root. Checkpoints: runs/soup/ckSTEP.pt (git show COMMIT:models/checkpoint-fp16.pt) or a .pt path; "dis" prints the DIS medium and zero-flow baselines.
"""Soup selection criteria that do not use flow-dev: held-out generated EPE and real-clip photometric error."""
import sys, os, json, numpy as np, cv2, torch
sys.path.insert(0, '.')
from efn_pilot.model.train import load_network, load_train_config, predict_torch
from efn_pilot.model.stream import GeneratedBatches
torch.set_num_threads(int(os.environ.get('T', '2')))
VAL = 'runs/soup/genval.npz'

def make_val(n=128):
    cfg = load_train_config('params/train.yaml')
    d = GeneratedBatches(cfg.stage_list(), 8, seed=424242, start_samples=700000, photo_dirs=tuple(cfg.photo_dirs),
                         photo_fraction=cfg.photo_fraction, flat_fraction=cfg.flat_fraction)
    xs, gs = [], []
    for x, g, v in d:
        xs.append(x.numpy().astype(np.uint8)); gs.append(g.numpy().astype(np.float32))
        if sum(len(a) for a in xs) >= n: break
    np.savez_compressed(VAL, x=np.concatenate(xs), g=np.concatenate(gs))

def clip_pairs():
    out = []
    for f, step in [('bikes.mp4', 6), ('tree.avi', 11)]:
        c = cv2.VideoCapture('../shared/data/video/' + f); fr = []
        while True:
            ok, im = c.read()
            if not ok: break
            fr.append(im)
        out += [(fr[i], fr[i + 1]) for i in range(0, len(fr) - 1, step)]
    return out

def photometric(a, b, flow):
    h, w = a.shape[:2]
    xx, yy = np.meshgrid(np.arange(w, dtype=np.float32), np.arange(h, dtype=np.float32))
    mx, my = xx + flow[..., 0], yy + flow[..., 1]
    wb = cv2.remap(cv2.cvtColor(b, cv2.COLOR_BGR2GRAY).astype(np.float32), mx, my, cv2.INTER_LINEAR)
    inside = (mx >= 0) & (mx <= w - 1) & (my >= 0) & (my <= h - 1)
    ga = cv2.cvtColor(a, cv2.COLOR_BGR2GRAY).astype(np.float32)
    return float(np.abs(ga - wb)[inside].mean())

def soup(steps):
    states = []
    for s in steps:
        n, _ = load_network(s if s.endswith('.pt') else f'runs/soup/ck{s}.pt')
        states.append({k: v.clone() for k, v in n.state_dict().items()})
    n.load_state_dict({k: sum(st[k] for st in states) / len(states) if states[0][k].is_floating_point() else states[-1][k]
                       for k in states[0]})
    return n.eval()

def criteria(net, pairs, val):
    with torch.no_grad():
        e = []
        for i in range(0, len(val['x']), 8):
            x = torch.from_numpy(val['x'][i:i + 8].astype(np.float32)); g = torch.from_numpy(val['g'][i:i + 8])
            p = net(x)[-1][:, :2]
            e.append(torch.linalg.norm(p - g, dim=1).mean(dim=(1, 2)))
        gen = float(torch.cat(e).mean())
    ph = float(np.mean([photometric(a, b, predict_torch(net, a, b)) for a, b in pairs]))
    return gen, ph

if __name__ == '__main__':
    if not os.path.exists(VAL): make_val()
    val = dict(np.load(VAL)); pairs = clip_pairs()
    if sys.argv[1] == 'dis':
        dis = cv2.DISOpticalFlow_create(cv2.DISOPTICAL_FLOW_PRESET_MEDIUM)
        g = lambda im: cv2.cvtColor(im, cv2.COLOR_BGR2GRAY)
        print('DIS medium photometric', np.mean([photometric(a, b, dis.calc(g(a), g(b), None)) for a, b in pairs]))
        print('zero flow photometric', np.mean([photometric(a, b, np.zeros(a.shape[:2] + (2,), np.float32)) for a, b in pairs]))
        sys.exit()
    for spec in sys.argv[1:]:
        gen, ph = criteria(soup(spec.split(',')), pairs, val)
        print(json.dumps({'soup': spec, 'gen_val_epe': round(gen, 4), 'clip_photometric': round(ph, 4)}), flush=True)
