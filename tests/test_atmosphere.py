import pytest

from windshear.symbolic import atmosphere


def test_sea_level_values():
    assert atmosphere.density_kg_m3(0.0) == pytest.approx(1.225, rel=1e-4)
    assert atmosphere.speed_of_sound_m_s(0.0) == pytest.approx(340.294, rel=1e-5)
    assert atmosphere.pressure_pa(0.0) == pytest.approx(101325.0)


def test_1000_m_against_published_isa_table():
    # ICAO Doc 7488 / ISO 2533: 1000 m: 281.65 K, 89874.6 Pa, 1.11164 kg/m^3, 336.434 m/s
    assert atmosphere.temperature_k(1000.0) == pytest.approx(281.65)
    assert atmosphere.pressure_pa(1000.0) == pytest.approx(89874.6, rel=1e-5)
    assert atmosphere.density_kg_m3(1000.0) == pytest.approx(1.11164, rel=1e-5)
    assert atmosphere.speed_of_sound_m_s(1000.0) == pytest.approx(336.434, rel=1e-5)
