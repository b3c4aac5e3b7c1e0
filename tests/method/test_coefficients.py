from safespeed.method.coefficients import TABLE_4_2_7

from tests.validation_data import METHOD_DIR, read_csv


def test_embedded_table_4_2_7_equals_the_published_csv():
    rows = read_csv(METHOD_DIR / "coefficients_table_4_2_7.csv")
    assert len(rows) == 16 == len(TABLE_4_2_7)
    for row in rows:
        expected = tuple(float(row[c]) for c in ("D_Fn4", "E_Fn3", "F_Fn2", "G_Fn1", "H_Fn0"))
        assert TABLE_4_2_7[(row["direction"], row["ship"], row["coef"])] == expected
