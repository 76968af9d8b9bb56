"""Maya .anim files: hand-written files read as worked by hand, round trips, line-numbered errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from facerig.curves.readers.anim import format_anim, parse_anim, write_anim
from facerig.curves.readers import read_curves
from facerig.curves.curve import INFINITY_TYPES, TANGENT_TYPES, Curve
from facerig.errors import InputError

HEADER = """animVersion 1.1;
mayaVersion 2024;
timeUnit film;
linearUnit cm;
angularUnit deg;
startTime 1;
endTime 48;
"""

SAMPLE = HEADER + """// exported from a blendShape node
anim weight.browInnerUp browInnerUp blendShape1 0 0 0;
animData {
  input time;
  output unitless;
  weighted 0;
  preInfinity constant;
  postInfinity linear;
  keys {
    0 0 flat fixed 1 0 0 30 1;   # out tangent fixed at 30 degrees
    24 1 fixed linear 1 0 0 -20 1;
    48 0.5 linear linear 1 0 1;
  }
}
anim weight.jawOpen jawOpen blendShape1 0 0 1;
animData {
  input time;
  output unitless;
  weighted 0;
  preInfinity constant;
  postInfinity constant;
  keys {
    0 0 step step 1 0 0;
    12 0.75 step step 1 0 0;
  }
}
"""


def test_sample_file_evaluates_as_worked_by_hand():
    curves = parse_anim(SAMPLE, source="sample.anim")
    assert list(curves) == ["browInnerUp", "jawOpen"]
    brow = curves["browInnerUp"]
    assert (brow.start, brow.end) == (0.0, 2.0)  # frames 0..48 at 24 fps
    m0, m1 = math.tan(math.radians(30)), math.tan(math.radians(-20))
    # First span, 1 s long, at its middle: Hermite with slopes m0, m1 per second.
    assert brow.evaluate(0.5) == pytest.approx(0.5 + (m0 - m1) / 8, abs=1e-12)
    # Second span is linear to linear: straight from 1 to 0.5; post-infinity continues it.
    np.testing.assert_allclose(brow.evaluate([1.5, 3.0]), [0.75, 0.0], atol=1e-12)
    assert brow.breakdown.tolist() == [False, False, True]
    jaw = curves["jawOpen"]
    np.testing.assert_allclose(jaw.evaluate([0.25, 0.5, 1.0]), [0.0, 0.75, 0.75])


def test_time_units():
    keys = "anim a a n 0 0 0;\nanimData {\n keys {\n 0 0 linear linear 1 0 0;\n" \
           " 30 1 linear linear 1 0 0;\n }\n}\n"
    ntsc = parse_anim("animVersion 1.1;\ntimeUnit ntsc;\n" + keys)["a"]
    assert ntsc.end == pytest.approx(1.0)
    nfps = parse_anim("animVersion 1.1;\ntimeUnit 23.976fps;\n" + keys)["a"]
    assert nfps.end == pytest.approx(30 * 1001 / 24000)
    given = parse_anim("animVersion 1.1;\n" + keys, fps=60)["a"]  # no timeUnit: fps given
    assert given.end == pytest.approx(0.5)
    default = parse_anim("animVersion 1.1;\n" + keys)["a"]  # Maya's default, film
    assert default.end == pytest.approx(30 / 24)


def test_radians_and_weighted_fixed_tangents():
    text = ("animVersion 1.1;\ntimeUnit sec;\nangularUnit rad;\nanim a a n 0 0 0;\n"
            "animData {\n weighted 1;\n keys {\n"
            f" 0 0 fixed fixed 1 0 0 0 1 {math.radians(60)} 1.2;\n"
            f" 1 1 fixed fixed 1 0 0 {math.radians(10)} 0.9 0 1;\n }}\n}}\n")
    curve = parse_anim(text)["a"]
    assert curve.weighted
    np.testing.assert_allclose(curve.out_angles[0], 60.0)
    # Handle ends of the Bezier: P1 = (0.4 cos 60, 0.4 sin 60), P2 = P3 - 0.3 (cos 10, sin 10).
    p = np.array([(0, 0), (0.2, 0.4 * math.sin(math.radians(60))),
                  (1 - 0.3 * math.cos(math.radians(10)), 1 - 0.3 * math.sin(math.radians(10))),
                  (1, 1)])
    u = 0.3
    x, y = ((1 - u) ** 3 * p[0] + 3 * (1 - u) ** 2 * u * p[1] + 3 * (1 - u) * u**2 * p[2]
            + u**3 * p[3])
    assert curve.evaluate(x) == pytest.approx(y, abs=1e-9)


def test_four_tangent_numbers_when_one_side_is_fixed():
    text = HEADER + "anim a a n 0 0 0;\nanimData {\n keys {\n 0 0 auto fixed 1 0 0 0 1 45 1;\n" \
                    " 24 1 fixed auto 1 0 0 -10 1 0 1;\n }\n}\n"
    curve = parse_anim(text)["a"]
    assert curve.out_angles[0] == 45.0 and curve.in_angles[1] == -10.0


def test_version_1_0_has_no_breakdown_field():
    text = "animVersion 1.0;\nanim a a n 0 0 0;\nanimData {\n keys {\n 0 0 linear linear 1 0;\n" \
           " 24 1 linear linear 1 0;\n }\n}\n"
    assert parse_anim(text)["a"].evaluate(0.5) == pytest.approx(0.5)


def test_leaf_names_that_collide_keep_their_node():
    block = "animData {\n keys {\n 0 0 auto auto 1 0 0;\n }\n}\n"
    text = HEADER + f"anim weight.smile smile faceA 0 0 0;\n{block}" \
                    f"anim weight.smile smile faceB 0 0 0;\n{block}anim eyes 0 1 0;\n" \
                    f"anim weight.blink blink faceB 0 0 1;\n{block}"
    # as the README says: the leaf, else node and full attribute path, as Maya names the plug
    assert list(parse_anim(text)) == ["faceA.weight.smile", "faceB.weight.smile", "blink"]


def test_the_time_unit_used_is_reported():
    notes: list[str] = []
    parse_anim(SAMPLE, source="a.anim", report=notes.append)
    assert notes == ["a.anim: key times in frames at 24 fps (its timeUnit)"]
    bare = SAMPLE.replace("timeUnit film;\n", "")
    parse_anim(bare, source="a.anim", fps=60, report=notes.append)
    parse_anim(bare, source="a.anim", report=notes.append)
    assert notes[1:] == ["a.anim: key times in frames at 60 fps (no timeUnit; the fps given)",
                         "a.anim: key times in frames at 24 fps (no timeUnit; Maya's default "
                         "film)"]
    assert parse_anim(bare, fps=60)["browInnerUp"].end == pytest.approx(48 / 60)


@pytest.mark.parametrize("text, line, message", [
    (SAMPLE.replace("24 1 fixed linear", "12 1 fixed linear").replace("48 0.5", "6 0.5"),
     19, "increasing time order"),
    (SAMPLE.replace("0 0 step step", "0 0 step bounce"), 30, "unknown out tangent type 'bounce'"),
    (SAMPLE.replace("24 1 fixed", "24 one fixed"), 18, "key value 'one' is not a number"),
    (SAMPLE.replace("30 1;   #", "30;   #"), 17, "takes 9 fields, got 8"),
    (SAMPLE.replace("weighted 0;\n  preInfinity constant;\n  postInfinity linear",
                    "weighted 2;\n  preInfinity constant;\n  postInfinity linear"),
     13, "weighted '2' must be 0 or 1"),
    (SAMPLE.replace("postInfinity linear", "postInfinity bounce"), 15, "unknown postInfinity"),
    (SAMPLE.replace("output unitless;\n  weighted 0;\n  preInfinity constant;\n  postInfinity "
                    "linear", "output unitless\n  weighted 0;\n  preInfinity constant;\n  "
                    "postInfinity linear"), 12, "is a ';' missing"),
    (SAMPLE[:SAMPLE.rindex("}")], 23, "animData block opened here is never closed"),
    (SAMPLE.replace("timeUnit film", "timeUnit films"), 3, "unknown time unit 'films'"),
    (SAMPLE.replace("mayaVersion 2024;", "mayaVersion 2024;\nfrobnicate 1;"), 3,
     "unknown statement 'frobnicate'"),
    (SAMPLE.replace("anim weight.jawOpen jawOpen blendShape1 0 0 1;", ""), 23,
     "animData without an 'anim'"),
    (HEADER + "anim a a n 0 0 0;\n", 8, "has no animData block"),
    (HEADER + "anim a a n 0 0 0;\nanimData {\n keys {\n }\n}\n", 10, "has no keys"),
    (HEADER + "anim a a n 0 0 0;\nanimData {\n input unitless;\n keys {\n }\n}\n", 10,
     "only time-driven"),
    (SAMPLE.replace("animVersion 1.1;\n", ""), 1, "missing the animVersion"),
    (HEADER + "}\n", 8, "'}' closes no block"),
])
def test_malformed_files_name_the_line(text, line, message):
    with pytest.raises(InputError, match=message) as info:
        parse_anim(text, source="bad.anim")
    assert str(info.value).startswith(f"bad.anim:{line}: "), str(info.value)
    assert info.value.exit_code == 2


def big_keys(count: int = 3000) -> list[str]:
    """Key lines in every layout: plain, one side fixed (2 or 4 numbers), both fixed."""
    layouts = ["{f} {v} auto spline 1 0 0;", "{f} {v} fixed linear 1 0 1 {a} 1.5;",
               "{f} {v} flat fixed 0 1 0 {a} 0.5;", "{f} {v} clamped fixed 1 0 0 0 1 {a} 2;",
               "{f} {v} fixed fixed 1 1 0 {a} 1.25 {b} 0.75;"]
    return [layouts[i % 5].format(f=2 * i, v=(i * 37 % 101) / 100, a=(i % 50) - 25,
                                  b=25 - (i % 40)) for i in range(count)]


def big_file(keys: list[str]) -> str:
    return HEADER + "anim a a n 0 0 0;\nanimData {\n  weighted 1;\n  keys {\n" + \
        "".join(f"    {k}\n" for k in keys) + "  }\n}\n"


def test_a_large_keys_block_reads_every_layout_as_written():
    keys = big_keys()
    keys[100] += "  // a comment after a key"
    keys[200] = keys[200][:-1] + " ;   "  # spaces around the ';'
    keys[300] = keys[300] + " " + keys.pop(301)  # two keys on one line
    keys[400] = keys[400].replace(" auto ", " auto\n    ")  # one key on two lines
    keys.insert(500, "# a comment line")
    keys.insert(600, ";")  # an empty statement
    curve = parse_anim(big_file(keys), source="big.anim")["a"]
    rows = [k.replace("\n", " ").split("//")[0].replace(";", " ; ").split()
            for k in keys if not k.startswith("#") and k != ";"]
    fields = [f for f in (w for r in rows for w in r)]
    expected, key = [], []
    for word in fields:
        if word == ";":
            expected.append(key)
            key = []
        else:
            key.append(word)
    assert len(curve) == len(expected) == 3000
    for got, words in zip(curve.keys, expected):
        numbers = [float(w) for w in words[7:]]
        in_fixed, out_fixed = words[2] == "fixed", words[3] == "fixed"
        if len(numbers) == 4 and in_fixed != out_fixed:
            numbers = numbers[:2] if in_fixed else numbers[2:]
        assert got.time == pytest.approx(float(words[0]) / 24, abs=1e-12)
        assert (got.value, got.in_type, got.out_type) == (float(words[1]), words[2], words[3])
        assert (got.tan_locked, got.weight_locked, got.breakdown) == \
            (words[4] == "1", words[5] == "1", words[6] == "1")
        assert (got.in_angle, got.in_weight) == (tuple(numbers[:2]) if in_fixed else (0, 1))
        assert (got.out_angle, got.out_weight) == (tuple(numbers[-2:]) if out_fixed else (0, 1))


@pytest.mark.parametrize("index, change, message", [
    (1000, lambda k: k.replace("auto spline 1 0 0", "auto spline 1 0"), "a key needs 7 fields"),
    (1001, lambda k: k.replace(" 1.5;", ";"), "tangents fixed/linear takes 9 fields, got 8"),
    (1002, lambda k: k.replace(" 0.5;", " half;"), "tangent angle/weight 'half' is not a number"),
    (1003, lambda k: k.replace(" 2;", " inf;"), "tangent angle/weight 'inf' is not a finite"),
    (1004, lambda k: k.replace(" 0.75;", " 0.75x;"), "tangent angle/weight '0.75x' is not"),
    (1005, lambda k: "x" + k, "key time 'x2010' is not a number"),
    (1006, lambda k: k.replace(" 0.54 ", " nan "), "key value 'nan' is not a finite number"),
    (1007, lambda k: k.replace(" 0 1 0 ", " 2 1 0 "), "tanLocked '2' must be 0 or 1"),
    (1008, lambda k: k.replace(" 1 0 0 ", " 1 yes 0 "), "weightLocked 'yes' must be 0 or 1"),
    (1009, lambda k: k.replace(" 1 1 0 ", " 1 1 -1 "), "breakdown '-1' must be 0 or 1"),
    (1010, lambda k: k.replace(" auto ", " bouncy "), "unknown in tangent type 'bouncy'"),
    (1011, lambda k: "1 0 auto auto 1 0 0;", "does not come after key"),
])
def test_a_fault_in_a_large_keys_block_names_its_line_and_value(index, change, message):
    keys = big_keys()
    keys[index] = change(keys[index])
    with pytest.raises(InputError, match=message) as info:
        parse_anim(big_file(keys), source="big.anim")
    assert str(info.value).startswith(f"big.anim:{index + 12}: "), str(info.value)


@pytest.mark.parametrize("first, second", [(1002, 2500), (2502, 1000)])
def test_the_first_fault_in_the_file_is_the_one_named(first, second):
    keys = big_keys()
    keys[first] = keys[first].replace(" 0.5;", " half;")  # flat/fixed keys (width 9)
    keys[second] = keys[second].replace(" 1 0 0;", " 1 0 9;")  # auto/spline keys (width 7)
    with pytest.raises(InputError) as info:
        parse_anim(big_file(keys), source="big.anim")
    assert str(info.value).startswith(f"big.anim:{min(first, second) + 12}: ")


def test_not_utf8_and_empty():
    with pytest.raises(InputError, match="not UTF-8"):
        parse_anim(b"animVersion 1.1;\n\xff\xfe", source="x.anim")
    with pytest.raises(InputError, match="no animated attributes"):
        parse_anim(HEADER, source="x.anim")


def test_writer_refuses_rates_maya_cannot_name():
    with pytest.raises(InputError, match="not one of Maya's time units"):
        format_anim({"a": Curve([0], [1])}, fps=31)


# -- round trips -----------------------------------------------------------------------

@st.composite
def anim_curves(draw):
    n = draw(st.integers(1, 7))
    frames = np.cumsum(draw(st.lists(st.integers(1, 40), min_size=n, max_size=n)))
    values = draw(st.lists(st.floats(-10, 10, allow_subnormal=False), min_size=n, max_size=n))
    types = st.lists(st.sampled_from(TANGENT_TYPES), min_size=n, max_size=n)
    angles = st.lists(st.floats(-89, 89), min_size=n, max_size=n)
    weights = st.lists(st.floats(0.01, 20), min_size=n, max_size=n)
    infinity = st.sampled_from(INFINITY_TYPES)
    return Curve(frames / 24.0, values, in_types=draw(types), out_types=draw(types),
                 in_angles=draw(angles), out_angles=draw(angles), in_weights=draw(weights),
                 out_weights=draw(weights), weighted=draw(st.booleans()),
                 pre_infinity=draw(infinity), post_infinity=draw(infinity),
                 tan_locked=draw(st.booleans()), breakdown=draw(st.booleans()))


@settings(max_examples=80, deadline=None)
@given(st.lists(anim_curves(), min_size=1, max_size=3))
def test_round_trip(curves):
    named = {f"shape{i}": c for i, c in enumerate(curves)}
    again = parse_anim(format_anim(named, fps=24.0), source="trip.anim")
    assert list(again) == list(named)
    for name, curve in named.items():
        back = again[name]
        assert (back.weighted, back.pre_infinity, back.post_infinity) == \
            (curve.weighted, curve.pre_infinity, curve.post_infinity)
        for a, b in zip(curve.keys, back.keys):
            assert a.__dict__ | {"time": 0} == b.__dict__ | {"time": 0}
            assert a.time == pytest.approx(b.time, abs=1e-12)
        t = np.linspace(curve.start - 2, curve.end + 2, 97)
        np.testing.assert_allclose(back.evaluate(t), curve.evaluate(t), atol=1e-9)


def test_write_and_read_a_file(tmp_path):
    curve = Curve([0, 0.5, 1.0], [0, 1, 0], in_types="spline", out_types="spline")
    path = write_anim(tmp_path / "out.anim", {"blendShape2.mouthSmileLeft": curve}, fps=60)
    text = path.read_text()
    assert "timeUnit ntscf;" in text
    assert "anim mouthSmileLeft mouthSmileLeft blendShape2 0 0 0;" in text
    assert "  30 1 spline spline 1 0 0;" in text  # 0.5 s at 60 fps, whole frames as integers
    back = read_curves(path)["mouthSmileLeft"]
    np.testing.assert_allclose(back.evaluate([0.25, 0.75]), curve.evaluate([0.25, 0.75]))
    assert [p.name for p in tmp_path.iterdir()] == ["out.anim"]  # no temporary left behind
