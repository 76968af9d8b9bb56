"""The comparison's report: the table, best method first, and a picture with a card per
result."""

from __future__ import annotations

from facerig.paper.report import markdown_table, report_picture


def test_markdown_table_lists_methods_best_first(results):
    table = markdown_table(list(results.values()))
    rows = [line.split("|")[1].strip() for line in table.splitlines()[2:]]
    assert len(rows) == len(results)
    methods = [name for name in rows if results[name].kind == "method"]
    means = [results[name].cross.mean for name in methods]
    assert means == sorted(means) and rows[: len(methods)] == methods


def test_report_picture_has_a_card_per_result(maps, results):
    picture = report_picture(maps, list(results.values()), tile=32)
    cards = 3 + len(results)
    rows = -(-cards // 2)
    assert picture.shape[2] == 3 and picture.shape[0] > rows * 32
    assert 0 <= picture.min() and picture.max() <= 1
