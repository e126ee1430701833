"""`efn-pilot flow` end to end through efn_pilot.cli.main: real images on disk, tiny ONNX models, .flo out."""
from __future__ import annotations

import csv
import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from efn_pilot.backends import litert_available
from efn_pilot.bench import synthetic_pair
from efn_pilot.cli import main
from efn_pilot.flow import endpoint_error, read_flo

from model_fixtures import (corrupt_file, pointwise_model, pointwise_reference, qdq_int8_model, spatial_model,
                            tflite_pointwise_model, wrong_io_model)

FLOW_DEV = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "flow-dev"


def _write_pair(tmp_path: Path, img1: np.ndarray, img2: np.ndarray, ext: str = ".png") -> tuple[str, str]:
    p1, p2 = tmp_path / f"a{ext}", tmp_path / f"b{ext}"
    assert cv2.imwrite(str(p1), img1) and cv2.imwrite(str(p2), img2)
    return str(p1), str(p2)


def _one_error_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: "), err
    return err[0]


def test_onnx_flow_at_input_resolution_with_viz(tmp_path, capsys):
    rng = np.random.default_rng(0)
    a, b = (rng.integers(0, 256, (77, 131, 3), dtype=np.uint8) for _ in range(2))
    f1, f2 = _write_pair(tmp_path, a, b)
    model = pointwise_model(tmp_path / "m.onnx", seed=3)
    out, viz = tmp_path / "out.flo", tmp_path / "out.png"
    rc = main(["flow", f1, f2, "--out", str(out), "--viz", str(viz), "--backend", "onnx", "--model", str(model),
               "--chunks", "2x3", "--overlap", "16", "--threads", "1"])
    assert rc == 0
    flow = read_flo(out)
    ref = pointwise_reference(model, np.concatenate([a, b], axis=2)[None])[0, ..., :2]
    assert flow.shape == (77, 131, 2)
    np.testing.assert_allclose(flow, ref, atol=1e-4)
    pic = cv2.imread(str(viz))
    assert pic is not None and pic.shape == (77, 131, 3)
    assert "77" in capsys.readouterr().out


def test_coarse_flag_fuses_a_whole_frame_pass(tmp_path, capsys):
    """--coarse: the written flow is the chunks' flow blended with the whole-frame pass at a chunk's size."""
    from efn_pilot.coarse_fusion import CoarseFusedEstimator
    from efn_pilot.estimator import PerceptionParams, make_perception

    rng = np.random.default_rng(1)
    a, b = (rng.integers(0, 256, (64, 96, 3), dtype=np.uint8) for _ in range(2))
    f1, f2 = _write_pair(tmp_path, a, b)
    model = pointwise_model(tmp_path / "m.onnx", seed=3)
    args = ["flow", f1, f2, "--backend", "onnx", "--model", str(model), "--threads", "1"]
    assert main([*args, "--out", str(tmp_path / "plain.flo")]) == 0
    assert main([*args, "--out", str(tmp_path / "coarse.flo"), "--coarse"]) == 0
    assert "+ coarse pass" in capsys.readouterr().out
    perc = make_perception(PerceptionParams(backend="onnx", model_path=str(model), threads=1, work_width=96,
                                            work_height=64, coarse_pass=True))
    assert isinstance(perc.estimator, CoarseFusedEstimator)
    want, _ = perc.estimator.estimate(a, b)
    np.testing.assert_allclose(read_flo(tmp_path / "coarse.flo"), want, atol=1e-5)
    assert not np.allclose(read_flo(tmp_path / "plain.flo"), want)


def test_refine_flag_adds_the_warped_second_pass(tmp_path, capsys):
    """--refine (with --coarse too): the written flow is the refined estimator's, and says so."""
    from efn_pilot.coarse_fusion import CoarseFusedEstimator
    from efn_pilot.estimator import PerceptionParams, make_perception
    from efn_pilot.warp_refine import WarpRefinedEstimator

    rng = np.random.default_rng(1)
    a, b = (rng.integers(0, 256, (64, 96, 3), dtype=np.uint8) for _ in range(2))
    f1, f2 = _write_pair(tmp_path, a, b)
    model = pointwise_model(tmp_path / "m.onnx", seed=3)
    args = ["flow", f1, f2, "--backend", "onnx", "--model", str(model), "--threads", "1"]
    assert main([*args, "--out", str(tmp_path / "refined.flo"), "--refine", "--coarse"]) == 0
    assert "+ coarse pass + refine pass" in capsys.readouterr().out
    perc = make_perception(PerceptionParams(backend="onnx", model_path=str(model), threads=1, work_width=96,
                                            work_height=64, coarse_pass=True, refine_pass=True))
    assert isinstance(perc.estimator, WarpRefinedEstimator) and isinstance(perc.estimator.first, CoarseFusedEstimator)
    want, _ = perc.estimator.estimate(a, b)
    np.testing.assert_allclose(read_flo(tmp_path / "refined.flo"), want, atol=1e-5)
    first, _ = perc.estimator.first.estimate(a, b)
    assert not np.allclose(first, want)


def test_prealign_flag_shifts_the_chunks_and_adds_the_shift_back(tmp_path, capsys):
    """--prealign on a 24 px translation: every chunk is shifted, and with a pointwise model (whose flow depends only
    on the two pixels it is given) the written flow is the model's on the shifted chunks plus the shift."""
    from efn_pilot.estimator import PerceptionParams, make_perception

    a, b = synthetic_pair(128, 192, shift_px=(24.0, 0.0), seed=2)
    f1, f2 = _write_pair(tmp_path, a, b)
    model = pointwise_model(tmp_path / "m.onnx", seed=3)
    args = ["flow", f1, f2, "--backend", "onnx", "--model", str(model), "--threads", "1"]
    assert main([*args, "--out", str(tmp_path / "aligned.flo"), "--prealign"]) == 0
    assert "+ pre-aligned (4 chunks shifted)" in capsys.readouterr().out
    perc = make_perception(PerceptionParams(backend="onnx", model_path=str(model), threads=1, work_width=192,
                                            work_height=128, prealign=True))
    want, _ = perc.estimator.estimate(a, b)
    assert np.abs(perc.estimator.last_shifts - (24, 0)).max() <= 1
    np.testing.assert_allclose(read_flo(tmp_path / "aligned.flo"), want, atol=1e-5)
    assert main([*args, "--out", str(tmp_path / "plain.flo")]) == 0
    assert np.abs(read_flo(tmp_path / "aligned.flo")[..., 0] - read_flo(tmp_path / "plain.flo")[..., 0]).mean() > 10
    assert main(["flow", f1, f2, "--backend", "dis", "--out", str(tmp_path / "dis.flo"), "--prealign"]) == 0
    assert "--prealign ignored" in capsys.readouterr().out


def test_work_size_and_dis_recover_a_translation(tmp_path):
    a, b = synthetic_pair(200, 300, shift_px=(4.0, -3.0), seed=1)
    f1, f2 = _write_pair(tmp_path, a, b)
    out = tmp_path / "dis.flo"
    assert main(["flow", f1, f2, "--out", str(out), "--backend", "dis", "--work", "150x100"]) == 0
    flow = read_flo(out)
    assert flow.shape == (200, 300, 2)
    np.testing.assert_allclose(np.median(flow[50:150, 75:225].reshape(-1, 2), axis=0), [4.0, -3.0], atol=0.5)


@pytest.mark.skipif(not (FLOW_DEV / "pairs.csv").is_file(), reason="shared flow-dev data not present")
def test_real_middlebury_pair_matches_opencv_dis(tmp_path):
    """A real dev-set pair at native size: the CLI's DIS path equals OpenCV DIS and beats zero flow."""
    with open(FLOW_DEV / "pairs.csv") as f:
        row = next(r for r in csv.DictReader(f) if r["dataset"] == "Middlebury")
    p1, p2 = FLOW_DEV / row["img1"], FLOW_DEV / row["img2"]
    out = tmp_path / "mb.flo"
    assert main(["flow", str(p1), str(p2), "--out", str(out), "--backend", "dis", "--dis-preset", "medium"]) == 0
    gt, pred = read_flo(FLOW_DEV / row["flow"]), read_flo(out)
    assert pred.shape == gt.shape
    grey = [cv2.cvtColor(cv2.imread(str(p)), cv2.COLOR_BGR2GRAY) for p in (p1, p2)]
    direct = cv2.DISOpticalFlow_create(cv2.DISOPTICAL_FLOW_PRESET_MEDIUM).calc(grey[0], grey[1], None)
    np.testing.assert_allclose(pred, direct, atol=1e-5)
    assert endpoint_error(pred, gt) < 0.5 * endpoint_error(np.zeros_like(gt), gt)


def test_bad_inputs_are_one_line_errors(tmp_path, capsys):
    rng = np.random.default_rng(1)
    a = rng.integers(0, 256, (48, 64, 3), dtype=np.uint8)
    f1, f2 = _write_pair(tmp_path, a, a)
    small = tmp_path / "small.png"
    cv2.imwrite(str(small), a[:32])
    garbage = tmp_path / "garbage.png"
    garbage.write_text("this is not a png")
    good = str(pointwise_model(tmp_path / "m.onnx"))
    out = str(tmp_path / "o.flo")
    cases = [
        (["flow", str(tmp_path / "nope.png"), f2, "--out", out, "--backend", "dis"], "nope.png: image file not found"),
        (["flow", str(garbage), f2, "--out", out, "--backend", "dis"], "garbage.png: not a readable image"),
        (["flow", f1, str(small), "--out", out, "--backend", "dis"], "frames must have the same size"),
        (["flow", f1, f2, "--out", out, "--backend", "onnx", "--model", str(wrong_io_model(tmp_path / "w.onnx"))],
         r"w.onnx: input 'frames' has shape"),
        (["flow", f1, f2, "--out", out, "--backend", "onnx", "--model", str(corrupt_file(tmp_path / "c.onnx"))],
         "c.onnx: not a loadable ONNX model"),
        (["flow", f1, f2, "--out", out, "--backend", "onnx", "--model", str(tmp_path / "gone.onnx")],
         "gone.onnx: ONNX model file not found"),
        (["flow", f1, f2, "--out", out, "--backend", "onnx", "--model", good, "--chunks", "2by2"],
         "chunks '2by2'"),
        (["flow", f1, f2, "--out", str(tmp_path / "no" / "dir" / "o.flo"), "--backend", "dis"], "cannot write .flo"),
        (["flow", f1, f2], "the following arguments are required: --out"),
        (["flow", f1, f2, "--out", out, "--backend", "cuda"], "invalid choice: 'cuda'"),
    ]
    for argv, expected in cases:
        assert main(argv) != 0, argv
        line = _one_error_line(capsys)
        assert expected in line, (argv, line)
    assert not Path(out).exists()


# ------------------------------------------------------------------ efn-pilot bench

def test_bench_reports_every_engine_layout_and_dis(tmp_path, capsys):
    fp32 = spatial_model(tmp_path / "net-fp32.onnx", seed=1)
    int8 = qdq_int8_model(fp32, tmp_path / "net-int8.onnx")
    tfl = tmp_path / "net-int8.tflite"
    if litert_available():
        tflite_pointwise_model(tfl, shape=(4, 176, 240))
    report = tmp_path / "bench.json"
    rc = main(["bench", "--model-onnx", str(int8), "--model-onnx-fp32", str(fp32), "--model-tflite", str(tfl),
               "--frames", "2", "--warmup", "1", "--threads", "1", "--report", str(report)])
    assert rc == 0
    data = json.loads(report.read_text())
    rows = {(r["engine"], r["layout"]): r for r in data["results"]}
    expected = {("onnx-fp32", "full"), ("onnx-fp32", "2x2"), ("onnx-int8", "full"), ("onnx-int8", "2x2"),
                ("onnx-fp32", "2x2+coarse"), ("onnx-int8", "2x2+coarse"),
                ("onnx-fp32", "2x2+refine"), ("onnx-int8", "2x2+refine"),
                ("onnx-fp32", "2x2+align"), ("onnx-int8", "2x2+align"),
                ("dis-ultrafast", "full"), ("dis-fast", "full"), ("dis-medium", "full")}
    if litert_available():
        expected |= {("tflite-int8", "2x2"), ("tflite-int8", "2x2+coarse"), ("tflite-int8", "2x2+refine"),
                     ("tflite-int8", "2x2+align")}  # fixed (4,176,240,6): no full frame
        assert any(s["engine"] == "tflite-int8" and s.get("layout") == "full" for s in data["skipped"])
    else:
        assert any(s["engine"] == "tflite-int8" for s in data["skipped"])
    assert set(rows) == expected
    assert rows[("onnx-int8", "full")]["batch_shape"] == [1, 352, 480, 6]
    assert rows[("onnx-int8", "2x2")]["batch_shape"] == [4, 176, 240, 6]
    assert rows[("onnx-int8", "2x2+coarse")]["batch_shape"] == [4, 176, 240, 6]  # the chunks' batch; + one frame
    assert rows[("onnx-int8", "2x2+refine")]["batch_shape"] == [4, 176, 240, 6]  # the chunks' batch, run twice
    assert rows[("dis-medium", "full")]["speed_vs_dis_medium"] == 1.0
    for r in data["results"]:
        lat = r["latency_ms"]
        assert r["fps"] > 0 and set(lat) == {"chunk", "infer", "stitch", "total", "behave", "non_infer"}
        assert all(0 <= v["p50"] <= v["p99"] for v in lat.values())
        assert lat["behave"]["p50"] > 0  # the default free_space behaviour ran on every frame
    assert data["flow_out_hw"] == [88, 120] and data["behaviour"] == "free_space"  # the daemon's grid
    table = capsys.readouterr().out
    assert "onnx-int8" in table and "dis-medium" in table and "x DIS-med" in table


def test_bench_skips_missing_models_and_fails_without_any(tmp_path, capsys):
    int8 = pointwise_model(tmp_path / "only.onnx")
    rc = main(["bench", "--model-onnx", str(int8), "--model-onnx-fp32", str(tmp_path / "no-fp32.onnx"),
               "--model-tflite", str(tmp_path / "no.tflite"), "--frames", "1", "--warmup", "0",
               "--report", str(tmp_path / "r.json")])
    assert rc == 0
    skipped = json.loads((tmp_path / "r.json").read_text())["skipped"]
    assert {s["engine"] for s in skipped} == {"onnx-fp32", "tflite-int8"}
    capsys.readouterr()
    rc = main(["bench", "--model-onnx", str(tmp_path / "x.onnx"), "--model-onnx-fp32", str(tmp_path / "y.onnx"),
               "--model-tflite", str(tmp_path / "z.tflite"), "--frames", "1"])
    assert rc != 0 and "bench found no flow model" in _one_error_line(capsys)
    rc = main(["bench", "--model-onnx", str(int8), "--grid-width", "-1", "--frames", "1"])
    assert rc != 0 and "--grid-width -1 must be >= 0" in _one_error_line(capsys)


def test_bench_names_an_unknown_engine_and_an_unreadable_video(tmp_path, capsys):
    int8 = pointwise_model(tmp_path / "only.onnx")
    rc = main(["bench", "--model-onnx", str(int8), "--only", "onnx-int8,dis-medium", "--frames", "1"])
    assert rc == 2
    assert "--only dis-medium: no such engine; allowed: onnx-fp32, onnx-int8" in _one_error_line(capsys)
    broken = tmp_path / "broken.mp4"
    broken.write_bytes(b"\x00" * 64)
    rc = main(["bench", "--model-onnx", str(int8), "--video", str(broken), "--frames", "1"])
    assert rc == 2 and f"--video {broken}: missing or has fewer than two readable frames" in _one_error_line(capsys)


def test_bench_full_resolution_without_behaviour(tmp_path):
    int8 = pointwise_model(tmp_path / "only.onnx")
    report = tmp_path / "r.json"
    rc = main(["bench", "--model-onnx", str(int8), "--model-onnx-fp32", str(tmp_path / "no.onnx"),
               "--model-tflite", str(tmp_path / "no.tflite"), "--frames", "2", "--warmup", "0",
               "--grid-width", "0", "--mode", "none", "--report", str(report)])
    data = json.loads(report.read_text())
    assert rc == 0 and data["flow_out_hw"] == [352, 480] and data["behaviour"] == "none"
    for r in data["results"]:
        lat = r["latency_ms"]
        assert lat["behave"]["p99"] == 0.0 and lat["non_infer"]["p50"] <= lat["total"]["p99"]


def test_bench_variants_and_only(tmp_path, capsys):
    """--variants adds 2x2 rows for each onnxruntime option / the S8S8 model / LiteRT without XNNPACK, each
    recording its options; --only keeps the named engines."""
    int8 = pointwise_model(tmp_path / "i8.onnx")
    s8 = pointwise_model(tmp_path / "s8.onnx", seed=3)
    tfl = tmp_path / "net.tflite"
    if litert_available():
        tflite_pointwise_model(tfl, shape=(4, 176, 240))
    report = tmp_path / "v.json"
    rc = main(["bench", "--model-onnx", str(int8), "--model-onnx-fp32", str(tmp_path / "none.onnx"),
               "--model-tflite", str(tfl), "--model-onnx-s8", str(s8), "--variants", "--frames", "1",
               "--warmup", "0", "--threads", "1", "--note", "test run",
               "--only", "onnx-int8,onnx-int8-s8s8,ort-spin-off,ort-opt-basic,tflite-int8,tflite-no-xnnpack",
               "--report", str(report)])
    assert rc == 0
    data = json.loads(report.read_text())
    rows = {(r["engine"], r["layout"]): r for r in data["results"]}
    assert data["note"] == "test run" and ("onnx-int8", "full") in rows
    assert rows[("ort-spin-off", "2x2")]["options"] == {"allow_spinning": False}
    assert rows[("ort-opt-basic", "2x2")]["options"] == {"opt_level": "basic"}
    assert ("onnx-int8-s8s8", "2x2") in rows and ("ort-spin-off", "full") not in rows
    assert not any(r["engine"] in ("onnx-fp32", "ort-spin-on") for r in data["results"])
    if litert_available():
        assert rows[("tflite-no-xnnpack", "2x2")]["options"] == {"xnnpack": False, "threads": 1}
        assert rows[("tflite-int8", "2x2")]["options"]["xnnpack"] is True
        assert rows[("tflite-int8", "2x2")]["in_place_path"] is True
