"""Captions and printed quantities come from the tables, in one wording."""

import pandas as pd
import pytest

from plectrum.presentation import plotting, report


def _revs(plucked):
    return pd.DataFrame({"pass": range(1, len(plucked) + 1), "plucked": plucked})


@pytest.mark.parametrize(("plucked", "words"), [
    ([True, False, False, False, False], "the first pass plucks, the next four fail"),
    ([True, False], "the first pass plucks, the second fails"),
    ([True, False, True, False, True], "passes 1, 3 and 5 pluck, passes 2 and 4 fail"),
    ([True, False, False, False, True], "passes 1 and 5 pluck, passes 2, 3 and 4 fail"),
    ([True, True], "both passes pluck"),
    ([True] * 4, "all 4 passes pluck"),
])
def test_passes_in_words(plucked, words):
    assert plotting.describe_passes(_revs(plucked)) == words


def test_caption_fills_its_template_and_stays_plain_text():
    text = plotting.caption("Fig. 8 at omega = {omega},\n  {zone}: {passes}.",
                            {"omega": "0.17", "zone": "symmetric zone", "passes": "x"})
    assert text == "Fig. 8 at omega = 0.17, symmetric zone: x.\n"
    with pytest.raises(KeyError):
        plotting.caption("{unknown}", {})


def test_thread_dependent_digits_are_printed_as_a_bound():
    for v in (1.57e-7, -1.15e-7):  # two BLAS thread counts, two signs: one text
        assert report.format_quantity("fe_relative_difference", v) == "< 1e-06"
    assert report.format_quantity("fe_relative_difference", 3e-5) == "3.0e-05"
    assert report.format_quantity("natural_frequency_hz", 257.685769) == "257.686"
