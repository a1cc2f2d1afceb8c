"""The user cache's files are written whole or not at all (`common.settings`)."""

from __future__ import annotations

from multiprocessing import get_context

import pytest

from common.settings import write_cache_file

BIG = 1 << 22  # large enough that a plain write would be seen half-done


def _write_many(path: str, byte: int) -> None:
    from pathlib import Path

    for _ in range(20):
        write_cache_file(Path(path), bytes([byte]) * BIG)


def test_two_processes_filling_one_entry_never_leave_it_half_written(tmp_path) -> None:
    path = tmp_path / "entry" / "model.bin"
    writers = [get_context("spawn").Process(target=_write_many, args=(str(path), b))
               for b in (1, 2)]
    for w in writers:
        w.start()
    seen = set()
    while any(w.is_alive() for w in writers):
        if path.exists():
            data = path.read_bytes()
            assert len(data) == BIG and len(set(data)) == 1  # one writer's whole file
            seen.add(data[0])
    assert all(w.join() is None and w.exitcode == 0 for w in writers)
    assert seen <= {1, 2} and path.read_bytes() in (b"\1" * BIG, b"\2" * BIG)
    assert [p.name for p in path.parent.iterdir()] == ["model.bin"]  # no temporary left


def test_a_failed_write_keeps_the_old_file_and_leaves_no_temporary(tmp_path) -> None:
    path = tmp_path / "model.bin"
    write_cache_file(path, b"old")
    with pytest.raises(TypeError):
        write_cache_file(path, "not bytes")  # type: ignore[arg-type]
    assert path.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["model.bin"]
