"""The global sensitivity study's docs tables (windshear.analyses.sensitivity_tables)."""

from windshear.analyses.sensitivity_tables import (
    FACTOR_LABELS,
    half_width,
    index_cell,
    pawn_text,
    precision_text,
    st_markdown,
)


def _case(strategy="pitch", h_c=None, pilot=True, st=None, pawn=None):
    st = st or {}
    pawn = pawn or {}
    return {"strategy": strategy, "h_c_m": h_c, "pilot": pilot, "p_crash": 0.25,
            "base_samples_left_out": 2,
            "h_min": {f: {"ST": st.get(f, [0.0, 0.0, 0.0])} for f in FACTOR_LABELS},
            "crash": {"critical": 0.1, **{f: {"pawn": [pawn.get(f, 0.0), None, None]}
                                          for f in FACTOR_LABELS}}}


def test_an_exact_zero_is_a_bare_zero_and_a_computed_value_keeps_its_interval():
    assert index_cell([0.0, 0.0, 0.0]) == "0"
    assert index_cell([0.0001, 0.0, 0.0002]) == "0.000"
    assert index_cell([0.5, 0.4, 0.62]) == "0.500 ± 0.110"
    assert index_cell([0.5, 0.4, 0.62], digits=2) == "0.50 ± 0.11"
    assert half_width([0.5, 0.4, 0.62]) == 0.5 * (0.62 - 0.4)


def test_pawn_lists_only_factors_over_the_threshold_largest_first():
    case = _case(pawn={"f_h": 0.3, "f_r": 0.5, "D_m": 0.05, "hold_gain_scale_d": 0.2})
    assert pawn_text(case) == "f_r 0.50, f_h 0.30, s_d 0.20"
    assert pawn_text(_case()) == "none"


def test_the_table_has_a_row_per_factor_and_a_column_per_case_and_names_the_widest():
    precise = {"design": {"base_samples": 4096},
               "cases": [_case(st={"f_r": [0.7, 0.66, 0.74]}),
                         _case("altitude", 40.0, st={"f_r": [0.2, 0.1, 0.4]})]}
    extra = {"design": {"base_samples": 256},
             "cases": [_case("altitude", 40.0, pilot=False, st={"f_r": [0.19, 0.1, 0.28]})]}
    table = st_markdown(precise, extra).splitlines()
    assert table[0] == "| factor | pitch | altitude 40 m | altitude 40 m, no pilot (N = 256) |"
    assert len(table) == 2 + len(FACTOR_LABELS) + 2
    assert table[2] == "| f_r | 0.700 ± 0.040 | 0.200 ± 0.150 | 0.19 ± 0.09 |"
    assert "f_r's in altitude 40 m" in precision_text(precise)
    assert "0.150" in precision_text(precise)
