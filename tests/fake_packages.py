"""Package files built in tests: a Debian .deb (ar + tar.xz) and a wheel (zip), for the pinned-package fetchers."""
from __future__ import annotations

import io
import tarfile
import zipfile
from pathlib import Path


def ar_archive(members: dict[str, bytes]) -> bytes:
    """A Unix ar archive of those members (the container of a .deb), odd sizes padded as ar requires."""
    out = bytearray(b"!<arch>\n")
    for name, data in members.items():
        header = f"{name + '/':<16}{0:<12}{0:<6}{0:<6}{'100644':<8}{len(data):<10}`\n".encode()
        assert len(header) == 60
        out += header + data + (b"\n" if len(data) % 2 else b"")
    return bytes(out)


def tar_xz(files: dict[str, bytes]) -> bytes:
    """A tar.xz with those files under './', as dpkg-deb writes a data archive."""
    buf = io.BytesIO()
    with tarfile.open(fileobj=buf, mode="w:xz") as tar:
        for name, data in files.items():
            info = tarfile.TarInfo("./" + name)
            info.size = len(data)
            tar.addfile(info, io.BytesIO(data))
    return buf.getvalue()


def write_deb(path: Path, files: dict[str, bytes]) -> Path:
    """A minimal .deb at path whose data archive holds those files (paths without './')."""
    path.write_bytes(ar_archive({"debian-binary": b"2.0\n", "control.tar.xz": tar_xz({"control": b"Package: fake\n"}),
                                 "data.tar.xz": tar_xz(files)}))
    return path


def write_wheel(path: Path, files: dict[str, bytes]) -> Path:
    """A wheel (zip) at path holding those files."""
    with zipfile.ZipFile(path, "w") as z:
        for name, data in files.items():
            z.writestr(name, data)
    return path
