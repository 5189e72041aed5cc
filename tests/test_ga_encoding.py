"""Chromosome decoding: exact cases for both decodings, and properties over random genomes."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gaher.config import ORIGINAL_PARAMS, SEARCHED_PARAMS
from gaher.ga.encoding import BITS_PER_PARAM, Encoding, genome_from_str, genome_to_str

SIX = SEARCHED_PARAMS
UNIT = ((0, 1000),) * 6


def paper(bounds=UNIT, searched=SIX) -> Encoding:
    return Encoding(tuple(searched), tuple(bounds), "paper")


def slot(code: int) -> str:
    return format(code, "011b")


def test_paper_decoding_maps_the_2048_codes_uniformly_onto_the_bounds():
    enc = paper(searched=("polyak",), bounds=((0, 1000),))
    # value = round(code * 1000 / 2047) / 1000
    cases = {0: 0.0, 1: 0.0, 2: 0.001, 1023: 0.5, 1024: 0.5, 1535: 0.75, 2046: 1.0, 2047: 1.0}
    for code, value in cases.items():
        assert enc.decode(genome_from_str(slot(code))) == {"polyak": value}


def test_paper_decoding_respects_narrow_bounds():
    enc = paper(searched=("gamma",), bounds=((200, 400),))
    # value = 0.2 + round(code * 200 / 2047) / 1000: 1024 -> 0.2 + 0.100 (100.05 rounds down)
    assert enc.decode(genome_from_str(slot(0))) == {"gamma": 0.2}
    assert enc.decode(genome_from_str(slot(1024))) == {"gamma": 0.3}
    assert enc.decode(genome_from_str(slot(2047))) == {"gamma": 0.4}


def test_original_decoding_reproduces_the_original_code_layout():
    enc = Encoding(SIX, UNIT, "original")
    # The original code's slices [0:10] [11:21] [22:33] [34:44] [45:55] [56:66], big-endian,
    # holding 950, 980, 1 (11 bits), 1, 300, 200; the never-read bits 10, 21, 33, 44, 55 are 0.
    bits = ("1110110110" "0" "1111010100" "0" "00000000001" "0" "0000000001" "0"
            "0100101100" "0" "0011001000")
    assert enc.decode(genome_from_str(bits)) == ORIGINAL_PARAMS
    assert genome_to_str(enc.encode(ORIGINAL_PARAMS)) == (
        "11101101100 11110101000 00000000001 00000000001 00100101100 00011001000")


def test_original_decoding_never_reads_five_bits_and_clips_to_one():
    enc = Encoding(SIX, UNIT, "original")
    unread = np.zeros(66, dtype=np.uint8)
    unread[[10, 21, 33, 44, 55]] = 1
    assert enc.decode(unread) == dict.fromkeys(SIX, 0.0)
    # 10-bit genes reach 1023 -> 1.023 -> clipped to 1; Q_lr's 11 bits reach 2047 -> 1.
    assert enc.decode(np.ones(66, dtype=np.uint8)) == dict.fromkeys(SIX, 1.0)
    q_lr_1500 = np.zeros(66, dtype=np.uint8)
    q_lr_1500[22:33] = genome_from_str("10111011100")  # 1500
    assert enc.decode(q_lr_1500)["q_lr"] == 1.0


def test_original_windows_apply_per_slot_for_a_subset():
    # Searching polyak and pi_lr: polyak reads bits 0-9 of slot 0, pi_lr bits 1-10 of slot 1.
    enc = Encoding(("polyak", "pi_lr"), ((0, 1000),) * 2, "original")
    assert enc.length == 22
    genome = genome_from_str("00000000011 10000000010")
    assert enc.decode(genome) == {"polyak": 0.001, "pi_lr": 0.002}


def test_bit_strings_group_eleven_bits_and_round_trip():
    genome = np.array([1, 0] * 11, dtype=np.uint8)
    text = genome_to_str(genome)
    assert text == "10101010101 01010101010"
    assert np.array_equal(genome_from_str(text), genome)
    with pytest.raises(ValueError, match="only 0, 1"):
        genome_from_str("0102")


def test_encode_refuses_values_outside_bounds_or_finer_than_a_thousandth():
    enc = paper(searched=("polyak",), bounds=((100, 500),))
    with pytest.raises(ValueError, match="polyak"):
        enc.encode({"polyak": 0.6})
    with pytest.raises(ValueError, match="three-decimal"):
        enc.encode({"polyak": 0.2005})


# --- properties ---------------------------------------------------------------------------

@st.composite
def encodings(draw) -> Encoding:
    searched = draw(st.lists(st.sampled_from(SIX), min_size=1, max_size=6, unique=True))
    searched = tuple(p for p in SIX if p in searched)
    bounds = []
    for _ in searched:
        lo = draw(st.integers(0, 999))
        bounds.append((lo, draw(st.integers(lo + 1, 1000))))
    return Encoding(searched, tuple(bounds), draw(st.sampled_from(("paper", "original"))))


@st.composite
def encoding_and_genome(draw) -> tuple[Encoding, np.ndarray]:
    enc = draw(encodings())
    bits = draw(st.lists(st.integers(0, 1), min_size=enc.length, max_size=enc.length))
    return enc, np.array(bits, dtype=np.uint8)


@settings(max_examples=100, deadline=None)
@given(encoding_and_genome())
def test_decoded_values_lie_within_bounds_at_three_decimals(case):
    enc, genome = case
    values = enc.decode(genome)
    assert list(values) == list(enc.searched)
    for (name, value), (lo, hi) in zip(values.items(), enc.bounds_milli, strict=True):
        assert lo / 1000 <= value <= hi / 1000
        assert value == round(value, 3), name


@settings(max_examples=100, deadline=None)
@given(encoding_and_genome())
def test_encode_of_decode_decodes_to_the_same_values(case):
    enc, genome = case
    values = enc.decode(genome)
    assert enc.decode(enc.encode(values)) == values


@settings(max_examples=100, deadline=None)
@given(st.data())
def test_every_three_decimal_value_in_bounds_round_trips(data):
    enc = data.draw(encodings())
    values = {name: data.draw(st.integers(lo, hi)) / 1000
              for name, (lo, hi) in zip(enc.searched, enc.bounds_milli, strict=True)}
    genome = enc.encode(values)
    assert genome.shape == (BITS_PER_PARAM * len(enc.searched),)
    assert enc.decode(genome) == values
