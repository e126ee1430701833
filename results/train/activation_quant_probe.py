"""Which activation tensor's int8 rounding costs the int8 ONNX its accuracy: dev EPE (2x2 chunks, no overlap, as
the bar) of the int8 QDQ file with one activation tensor at a time left in float (its QuantizeLinear ->
DequantizeLinear pair bypassed), beside the int8 and fp32 files.

Why: training enc1 on its int8-rounded weights (enc1_int8_weights) removed the weight-rounding loss, and rounding
enc1's input (the prefiltered frames) to integer grey levels costs nothing (Middlebury 1.576 -> 1.575 px at step
139000), yet int8 2x2 Middlebury stayed 10.7% over fp32 there: the rest is activation rounding somewhere.

Usage, from the repository root (onnxruntime, 1 thread; ~5 s per tensor):
    python results/train/activation_quant_probe.py MODELS_DIR --report OUT.json [--datasets Middlebury,Yosemite]
"""
from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

import onnx
import onnx.numpy_helper

from efn_pilot.evaluate import EvalConfig, _datasets_from_args, evaluate

DATA = Path("../shared/data/flow-dev")


def activation_qdq(model: onnx.ModelProto) -> list[tuple[str, str, str]]:
    """(tensor, Q node name, DQ output) for every quantised activation (a QuantizeLinear of a non-constant)."""
    consts = {i.name for i in model.graph.initializer}
    dq_of = {n.input[0]: n for n in model.graph.node if n.op_type == "DequantizeLinear"}
    out = []
    for n in model.graph.node:
        if n.op_type == "QuantizeLinear" and n.input[0] not in consts and n.output[0] in dq_of:
            out.append((n.input[0], n.name, dq_of[n.output[0]].output[0]))
    return out


def _zero_point(model: onnx.ModelProto, q_name: str) -> int:
    q = next(n for n in model.graph.node if n.name == q_name)
    init = {i.name: i for i in model.graph.initializer}
    return int(onnx.numpy_helper.to_array(init[q.input[2]])) if len(q.input) > 2 and q.input[2] in init else 0


def bypass(model: onnx.ModelProto, tensor: str, q_name: str, dq_out: str) -> onnx.ModelProto:
    """A copy whose consumers of dq_out read the float tensor instead (the orphaned Q/DQ pair stays, unused).

    The quantiser drops a ReLU after a conv when the uint8 zero point is 0 (the clip at 0 does its work): such a
    tensor is the conv's raw output, so the float path gets a Relu back."""
    m = onnx.ModelProto()
    m.CopyFrom(model)
    src = tensor
    if _zero_point(model, q_name) == 0:
        src = tensor + "_probe_relu"
        m.graph.node.append(onnx.helper.make_node("Relu", [tensor], [src], name=src))
    for n in m.graph.node:
        for i, name in enumerate(n.input):
            if name == dq_out:
                n.input[i] = src
    for o in m.graph.output:
        if o.name == dq_out:
            raise ValueError(f"{dq_out} is a graph output")
    return m


def epe(path: Path, datasets: list) -> dict[str, float]:
    cfg = EvalConfig("x", "onnx", str(path), "2x2", 0)
    rep = evaluate(datasets, [cfg], threads=1, log=lambda s: None)
    return {k: v["epe"]["x"] for k, v in rep["datasets"].items()}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("models_dir", type=Path)
    ap.add_argument("--report", type=Path, required=True)
    ap.add_argument("--datasets", default="Middlebury,Yosemite")
    a = ap.parse_args()
    wanted = set(a.datasets.split(","))
    datasets = [d for d in _datasets_from_args(DATA, None) if d.name in wanted]
    int8_path = a.models_dir / "edgeflownet-int8.onnx"
    model = onnx.load(str(int8_path))
    out: dict = {"models_dir": str(a.models_dir), "chunks": "2x2+0",
                 "fp32": epe(a.models_dir / "edgeflownet-fp32.onnx", datasets), "int8": epe(int8_path, datasets),
                 "one_tensor_float": {}}
    print("fp32", out["fp32"], "int8", out["int8"], flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        for tensor, q_name, dq_out in activation_qdq(model):
            p = Path(tmp) / "v.onnx"
            onnx.save(bypass(model, tensor, q_name, dq_out), str(p))
            out["one_tensor_float"][tensor] = epe(p, datasets)
            print(tensor, {k: round(v, 4) for k, v in out["one_tensor_float"][tensor].items()}, flush=True)
    a.report.write_text(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
