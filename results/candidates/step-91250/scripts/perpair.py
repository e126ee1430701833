"""Per-pair dev EPE (fp32 full) of checkpoints: which Middlebury/Yosemite pairs moved."""
import csv, sys
from pathlib import Path
import cv2, numpy as np, torch
torch.set_num_threads(1)
from efn_pilot.model.train import load_network, predict_torch
from efn_pilot.flow import read_flo
csvp = Path('../shared/data/flow-dev/pairs.csv')
rows = [r for r in csv.DictReader(open(csvp)) if r['dataset'] in ('Middlebury', 'Yosemite')]
for ck in sys.argv[1:]:
    net, blob = load_network(ck); net.eval()
    out = []
    for r in rows:
        a = cv2.imread(str(csvp.parent / r['img1'])); b = cv2.imread(str(csvp.parent / r['img2']))
        gt = read_flo(csvp.parent / r['flow']); ok = np.isfinite(gt).all(-1) & (np.abs(np.nan_to_num(gt)) < 1e9).all(-1)
        p = predict_torch(net, a, b)
        out.append(f"{r['id']} {np.linalg.norm(p - np.nan_to_num(gt), axis=-1)[ok].mean():.3f}")
    print(Path(ck).name, blob.get('step'), ' | '.join(out), flush=True)
