"""Reading a file of knowledge: every reason it cannot be read is a located error."""

from __future__ import annotations

from pathlib import Path

import pytest

from sneps.errors import SnepsError, read_source


def test_bytes_that_are_not_utf8_are_located_at_their_line_and_column(tmp_path: Path) -> None:
    f = tmp_path / "k.snepslog"
    f.write_bytes(b"a.\nbb(\xff).\n")
    with pytest.raises(SnepsError) as err:
        read_source(f)
    assert err.value.format().startswith(f"{f}:2:4: error: not UTF-8 text")


def test_a_directory_is_said_to_be_a_directory_not_missing(tmp_path: Path) -> None:
    with pytest.raises(SnepsError, match="is a directory"):
        read_source(tmp_path)


def test_a_missing_file_says_so(tmp_path: Path) -> None:
    with pytest.raises(SnepsError, match="no such file"):
        read_source(tmp_path / "nothing.snepslog")


def test_a_device_such_as_dev_null_reads_as_empty_knowledge() -> None:
    assert read_source("/dev/null") == ""


def test_a_byte_order_mark_at_the_start_of_a_file_is_not_read_as_text(tmp_path: Path) -> None:
    f = tmp_path / "k.snlog"
    f.write_bytes("\ufeffMan(a).\r\nMan(?x)?\r\n".encode())
    assert read_source(f) == "Man(a).\r\nMan(?x)?\r\n"
