"""`efn-pilot eval`: real onnxruntime sessions on a tiny exported model, real OpenCV DIS, real dataset files."""
from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from efn_pilot import cli, evaluate
from efn_pilot.flow import endpoint_error, endpoint_error_sums_by_speed
from efn_pilot.model.datasets import detect_datasets, write_kitti_flow

DEV = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "flow-dev"


@pytest.fixture(scope="module")
def models_dir(tmp_path_factory) -> Path:
    """fp32 + int8 ONNX of a random width-8 EdgeFlowNet under the shipped file names."""
    torch = pytest.importorskip("torch", reason="making the tiny test model needs torch")
    from efn_pilot.model.export import FP32_NAME, INT8_NAME, export_onnx
    from efn_pilot.model.network import EdgeFlowNet, NetworkSpec
    from efn_pilot.model.quantize import quantize_int8, calibration_frames

    d = tmp_path_factory.mktemp("models")
    torch.manual_seed(0)
    net = EdgeFlowNet(NetworkSpec(width=8)).eval()
    with torch.no_grad():
        for head in (net.head1, net.head2, net.head3):
            head.weight.mul_(30.0)
    export_onnx(net, d / FP32_NAME)
    quantize_int8(d / FP32_NAME, d / INT8_NAME, calibration_frames(2, 0))
    return d


def _kitti_shift_tree(root: Path, dx: int = 3, dy: int = -2, h: int = 160, w: int = 224) -> None:
    """A KITTI-2015 tree with one pair: a smooth texture translated by (dx, dy) px, exact flow, all valid."""
    rng = np.random.default_rng(4)
    big = cv2.GaussianBlur(rng.integers(0, 256, (h + 40, w + 40, 3)).astype(np.float32), (0, 0), 2.0)
    big = cv2.normalize(big, None, 0, 255, cv2.NORM_MINMAX).astype(np.uint8)
    y0 = x0 = 20
    img1 = big[y0 : y0 + h, x0 : x0 + w]
    img2 = big[y0 - dy : y0 - dy + h, x0 - dx : x0 - dx + w]  # img2(p + d) = img1(p): flow = d
    base = root / "training"
    (base / "image_2").mkdir(parents=True)
    (base / "flow_occ").mkdir()
    cv2.imwrite(str(base / "image_2" / "000000_10.png"), img1)
    cv2.imwrite(str(base / "image_2" / "000000_11.png"), img2)
    flow = np.broadcast_to(np.array([dx, dy], np.float32), (h, w, 2))
    write_kitti_flow(base / "flow_occ" / "000000_10.png", flow, np.ones((h, w), bool))


def test_eval_on_a_kitti_tree_scores_dis_and_network_configs(tmp_path: Path, models_dir: Path) -> None:
    _kitti_shift_tree(tmp_path / "kitti")
    configs, skipped = evaluate.default_configs(models_dir)
    assert list(skipped) == ["tflite-2x2@480x352", "tflite-2x2+coarse@480x352", "tflite-2x2+refine@480x352",
                             "tflite-2x2+coarse+refine@480x352", "tflite-2x2+align@480x352"]  # no .tflite here
    names = [c.name for c in configs]
    assert names == ["fp32-full", "fp32-2x2+0", "fp32-2x2+16", "fp32-2x2+32", "fp32-2x2+64", "fp32-2x2+0+coarse",
                     "fp32-2x2+0+refine", "fp32-2x2+0+align", "int8-full", "int8-2x2+0", "int8-2x2+16", "int8-2x2+32",
                     "int8-2x2+64", "int8-2x2+0+coarse", "int8-2x2+0+refine", "int8-2x2+0+align",
                     "int8-2x2+0+coarse+refine", "int8-2x2@480x352", "int8-2x2+coarse@480x352",
                     "int8-2x2+refine@480x352", "int8-2x2+coarse+refine@480x352", "int8-2x2+align@480x352",
                     "dis-fast", "dis-medium"]
    assert [c.prealign for c in configs if c.name.endswith("align") or "align@" in c.name] == [True] * 3
    rep = evaluate.evaluate(detect_datasets(tmp_path / "kitti"), configs, log=lambda s: None)
    d = rep["datasets"]["KITTI-2015"]
    assert d["pairs"] == 1 and len(rep["pairs"]) == 1
    assert d["epe"]["dis-medium"] < 1.0 < np.hypot(3, 2)  # DIS finds the shift; zero flow would score 3.6
    assert d["ratio_to_dis_medium"]["dis-medium"] == pytest.approx(1.0)
    assert d["epe"]["fp32-full"] != d["epe"]["fp32-2x2+0"]  # chunking really changes what the network sees
    rel = d["int8_vs_fp32_rel"]["2x2+32"]
    assert rel == pytest.approx((d["epe"]["int8-2x2+32"] - d["epe"]["fp32-2x2+32"]) / d["epe"]["fp32-2x2+32"])
    assert all(v > 0 for v in d["fps"].values())
    assert d["epe"]["int8-2x2@480x352"] != d["epe"]["int8-2x2+0"]  # resized to the work size, flow scaled back
    assert "2x2+0+coarse" in d["int8_vs_fp32_rel"] and np.isfinite(d["epe"]["int8-2x2+coarse@480x352"])
    assert "2x2+0+align" in d["int8_vs_fp32_rel"] and np.isfinite(d["epe"]["int8-2x2+align@480x352"])
    assert "2x2+0+refine" in d["int8_vs_fp32_rel"] and np.isfinite(d["epe"]["int8-2x2+coarse+refine@480x352"])
    assert d["epe"]["int8-2x2+0+refine"] != d["epe"]["int8-2x2+0"]  # the second pass changed the flow
    table = evaluate.format_table(rep)
    assert "int8-2x2+64" in table and "KITTI-2015" in table


def test_speed_bands_split_the_error_by_ground_truth_magnitude() -> None:
    gt = np.zeros((4, 4, 2), np.float32)
    gt[0] = (3.0, 4.0)  # speed 5: s0-10
    gt[1] = (0.0, 10.0)  # speed exactly 10: s10-40 (lower bound inclusive)
    gt[2] = (30.0, 40.0)  # speed 50: s40+
    gt[3] = (6.0, 8.0)  # speed 10 too
    gt[3, 0] = np.nan  # unknown ground truth: in no band
    pred = gt.copy()
    pred[0, :, 0] += 1.0  # EPE 1 in s0-10
    pred[1, :, 1] -= 2.0  # EPE 2 in s10-40
    pred[2, :, 0] += 3.0  # EPE 3 in s40+
    pred = np.nan_to_num(pred)
    valid = np.ones((4, 4), bool)
    valid[2, 3] = False
    sums = endpoint_error_sums_by_speed(pred, gt, valid)
    assert sums["s0-10"] == pytest.approx((4.0, 4))
    assert sums["s10-40"] == pytest.approx((8.0, 4 + 3))  # row 3 has EPE 0 on its 3 known pixels
    assert sums["s40+"] == pytest.approx((9.0, 3))
    assert sum(t for t, _ in sums.values()) / sum(n for _, n in sums.values()) == pytest.approx(
        endpoint_error(pred, gt, valid))


def test_dataset_speed_bands_pool_pixels_over_pairs(tmp_path: Path) -> None:
    """Two KITTI pairs, one moving 3.6 px and one 15 px: each band's EPE is that pair's, the shares are 1/2."""
    root = tmp_path / "kitti"
    rng = np.random.default_rng(4)
    h, w = 160, 224
    base = root / "training"
    (base / "image_2").mkdir(parents=True)
    (base / "flow_occ").mkdir()
    for i, (dx, dy) in enumerate([(3, -2), (15, 0)]):
        big = cv2.GaussianBlur(rng.integers(0, 256, (h + 40, w + 40, 3)).astype(np.float32), (0, 0), 2.0)
        big = cv2.normalize(big, None, 0, 255, cv2.NORM_MINMAX).astype(np.uint8)
        cv2.imwrite(str(base / "image_2" / f"{i:06d}_10.png"), big[20 : 20 + h, 20 : 20 + w])
        cv2.imwrite(str(base / "image_2" / f"{i:06d}_11.png"), big[20 - dy : 20 - dy + h, 20 - dx : 20 - dx + w])
        write_kitti_flow(base / "flow_occ" / f"{i:06d}_10.png",
                         np.broadcast_to(np.array([dx, dy], np.float32), (h, w, 2)), np.ones((h, w), bool))
    cfgs = [evaluate.EvalConfig("dis-medium", "dis", "medium")]
    rep = evaluate.evaluate(detect_datasets(root), cfgs, log=lambda s: None)
    d = rep["datasets"]["KITTI-2015"]
    slow, fast = (p["epe"]["dis-medium"] for p in rep["pairs"])
    assert d["epe_by_speed"]["dis-medium"]["s0-10"] == pytest.approx(slow)
    assert d["epe_by_speed"]["dis-medium"]["s10-40"] == pytest.approx(fast)
    assert np.isnan(d["epe_by_speed"]["dis-medium"]["s40+"])
    assert d["speed_share"] == pytest.approx({"s0-10": 0.5, "s10-40": 0.5, "s40+": 0.0})
    assert rep["pairs"][1]["epe_by_speed"]["dis-medium"]["s10-40"] == pytest.approx(fast)
    table = evaluate.format_table(rep)
    assert "by ground-truth speed" in table and "s10-40 50.0%" in table


def test_overlap_too_large_for_a_small_image_gives_nan_not_a_crash(tmp_path: Path, models_dir: Path) -> None:
    _kitti_shift_tree(tmp_path, h=96, w=128)  # 2x2 cores of 48 px cannot carry a 64 px overlap
    cfgs = [evaluate.EvalConfig("fp32-2x2+64", "onnx", str(models_dir / "edgeflownet-fp32.onnx"), "2x2", 64),
            evaluate.EvalConfig("fp32-2x2+16", "onnx", str(models_dir / "edgeflownet-fp32.onnx"), "2x2", 16)]
    rep = evaluate.evaluate(detect_datasets(tmp_path), cfgs, log=lambda s: None)
    epe = rep["datasets"]["KITTI-2015"]["epe"]
    assert np.isnan(epe["fp32-2x2+64"]) and np.isfinite(epe["fp32-2x2+16"])
    assert "overlap" in rep["pairs"][0]["unsupported"]["fp32-2x2+64"]


def test_missing_models_are_skipped_and_dis_still_runs(tmp_path: Path) -> None:
    _kitti_shift_tree(tmp_path / "kitti")
    out = tmp_path / "r.json"
    assert evaluate.main(["--data", str(tmp_path), "--models-dir", str(tmp_path / "none"),
                          "--report", str(out)]) == 0
    rep = json.loads(out.read_text())
    assert [c["name"] for c in rep["configs"]] == ["dis-fast", "dis-medium"]
    assert "fp32-full" in rep["skipped"] and "int8-2x2+64" in rep["skipped"]
    assert rep["datasets"]["KITTI-2015"]["int8_vs_fp32_rel"] == {}


@pytest.mark.skipif(not (DEV / "pairs.csv").is_file(), reason="shared dev flow set (../shared/data/flow-dev) absent")
def test_eval_cli_on_dev_pairs_writes_the_report(tmp_path: Path, models_dir: Path) -> None:
    out = tmp_path / "eval.json"
    rc = cli.main(["eval", "--data", str(DEV), "--models-dir", str(models_dir), "--quick", "--max-pairs", "1",
                   "--report", str(out)])
    assert rc == 0
    rep = json.loads(out.read_text())
    assert {"FlyingChairs", "Middlebury", "Yosemite"} <= set(rep["datasets"])
    assert {c["name"] for c in rep["configs"]} >= {"fp32-full", "int8-2x2+32", "dis-fast", "dis-medium"}
    first = next(p for p in rep["pairs"] if p["dataset"] == "FlyingChairs")
    sample = detect_datasets(DEV)[0].samples[0].load()
    dis = cv2.DISOpticalFlow_create(cv2.DISOPTICAL_FLOW_PRESET_MEDIUM)
    grey = [cv2.cvtColor(im, cv2.COLOR_BGR2GRAY) for im in (sample.img1, sample.img2)]
    expect = endpoint_error(dis.calc(grey[0], grey[1], None), sample.flow, sample.valid)
    assert first["epe"]["dis-medium"] == pytest.approx(expect, rel=1e-6)
    assert all(np.isfinite(v) for p in rep["pairs"] for v in p["epe"].values())


def test_bad_data_path_is_a_one_line_error(tmp_path: Path, capsys) -> None:
    assert cli.main(["eval", "--data", str(tmp_path / "nowhere")]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "nowhere" in err[0] and "no such file" in err[0]


def test_tflite_operating_point_is_evaluated_when_the_file_exists(tmp_path: Path, models_dir: Path) -> None:
    pytest.importorskip("tensorflow", reason="making the .tflite needs tensorflow-cpu (export-time tool only)")
    import shutil

    import torch

    from efn_pilot.backends import litert_available
    from efn_pilot.model.export import weights_nhwc
    from efn_pilot.model.network import EdgeFlowNet, NetworkSpec
    from efn_pilot.model.tflite_export import convert_tflite

    if not litert_available():
        pytest.skip("ai-edge-litert not installed")
    d = tmp_path / "models"
    shutil.copytree(models_dir, d)
    torch.manual_seed(0)
    convert_tflite(weights_nhwc(EdgeFlowNet(NetworkSpec(width=8))), d / evaluate.TFLITE_FILE, calib_frames=4)
    _kitti_shift_tree(tmp_path / "kitti")
    configs, skipped = evaluate.default_configs(d, quick=True)
    assert "tflite-2x2@480x352" in [c.name for c in configs] and not skipped
    rep = evaluate.evaluate(detect_datasets(tmp_path / "kitti"), [c for c in configs if c.kind == "tflite"],
                            log=lambda s: None)
    assert np.isfinite(rep["datasets"]["KITTI-2015"]["epe"]["tflite-2x2@480x352"])


SHIPPED_INT8 = Path(__file__).resolve().parents[1] / "models" / "edgeflownet-int8.onnx"


@pytest.mark.skipif(not SHIPPED_INT8.is_file(), reason="shipped model absent")
def test_without_models_dir_eval_finds_the_installed_models_from_any_folder(tmp_path: Path, monkeypatch) -> None:
    _kitti_shift_tree(tmp_path / "kitti")
    monkeypatch.chdir(tmp_path)  # no models/ here: the daemon's lookup (beside the package) must apply
    out = tmp_path / "r.json"
    assert evaluate.main(["--data", str(tmp_path / "kitti"), "--quick", "--report", str(out)]) == 0
    rep = json.loads(out.read_text())
    assert "int8-2x2+0" in [c["name"] for c in rep["configs"]]
    assert "int8-2x2+0" not in rep["skipped"]


@pytest.mark.parametrize("threads", ["0", "-2"])
def test_threads_below_one_is_a_usage_error(tmp_path: Path, capsys, threads: str) -> None:
    assert cli.main(["eval", "--data", str(tmp_path), "--threads", threads]) == cli.EXIT_USAGE
    assert capsys.readouterr().err.strip() == f"error: --threads {threads}: must be >= 1"


def test_unwritable_report_is_refused_before_the_evaluation(tmp_path: Path, capsys, monkeypatch) -> None:
    _kitti_shift_tree(tmp_path / "kitti")
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    monkeypatch.setattr(evaluate, "evaluate", lambda *a, **k: pytest.fail("evaluated before the --report check"))
    assert cli.main(["eval", "--data", str(tmp_path / "kitti"), "--models-dir", str(tmp_path / "none"),
                     "--report", str(blocker / "r.json")]) == cli.EXIT_USAGE
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: --report ") and "cannot create its folder" in err and "\n" not in err


def test_a_report_write_that_fails_after_the_evaluation_is_one_line(tmp_path: Path, capsys, monkeypatch) -> None:
    _kitti_shift_tree(tmp_path / "kitti")
    report = tmp_path / "out" / "r.json"
    real = evaluate.evaluate

    def evaluate_then_lose_the_folder(*args, **kwargs):
        rep = real(*args, **kwargs)
        (tmp_path / "out").rmdir()
        (tmp_path / "out").write_text("now a file")  # the folder went away during the run
        return rep

    monkeypatch.setattr(evaluate, "evaluate", evaluate_then_lose_the_folder)
    assert cli.main(["eval", "--data", str(tmp_path / "kitti"), "--models-dir", str(tmp_path / "none"),
                     "--report", str(report)]) == cli.EXIT_ERROR
    err = capsys.readouterr().err.strip().splitlines()[-1]  # after the skip lines of the absent models
    assert err.startswith(f"error: --report {report}: cannot write (") and "\n" not in err
