"""bf16: auto picks bf16 only where the hardware computes it; emulated bf16 made training 10x slower."""
from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("torch")

from efn_pilot.model import train as tr  # noqa: E402

AVX2_EPYC = {"fpu", "sse2", "avx", "avx2", "fma"}
AMX_XEON = AVX2_EPYC | {"avx512f", "avx512_bf16", "amx_bf16", "amx_tile"}


def test_auto_is_fp32_without_native_bf16_and_bf16_with_it():
    on, why = tr.resolve_bf16("auto", "cpu", flags=AVX2_EPYC)
    assert on is False and "fp32" in why and "emulated" in why
    on, why = tr.resolve_bf16("auto", "cpu", flags=AMX_XEON)
    assert on is True and "amx_bf16" in why and "avx512_bf16" in why
    assert tr.resolve_bf16("auto", "cpu", flags={"avx512_bf16"})[0] is True


def test_explicit_settings_win_over_the_flags():
    assert tr.resolve_bf16(False, "cpu", flags=AMX_XEON)[0] is False
    on, why = tr.resolve_bf16(True, "cpu", flags=AVX2_EPYC)
    assert on is True and "emulated" in why


def test_cpu_flags_reads_the_flags_line(tmp_path):
    info = tmp_path / "cpuinfo"
    info.write_text("processor\t: 0\nmodel name\t: X\nflags\t\t: fpu avx2 amx_bf16\n\nprocessor\t: 1\nflags\t: fpu\n")
    assert tr.cpu_flags(info) == {"fpu", "avx2", "amx_bf16"}
    assert tr.cpu_flags(tmp_path / "missing") == set()


@pytest.mark.parametrize("bad", ["yes", 1.5, None])
def test_config_rejects_other_values_naming_the_key(bad):
    with pytest.raises(ValueError, match="bf16"):
        tr.TrainConfig(bf16=bad)


def test_the_shipped_config_says_auto():
    assert tr.load_train_config(Path(__file__).parents[1] / "params" / "train.yaml").bf16 == "auto"
