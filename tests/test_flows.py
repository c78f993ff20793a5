"""Must show 2-4: Taylor-Green decay, Poiseuille centre-line velocity, hydrostatic rest."""
from .conftest import RATCHET, recorded, run_case


def test_poiseuille_centerline_within_one_percent():
    result, _ = run_case("poiseuille")
    m = result["metrics"]
    print(f"poiseuille 40 across: centre-line rel. error {m['centerline_rel_error']:.4%}")
    assert result["status"] == "ok"
    assert m["transient_fraction"] < 1e-3      # t_end is long enough that steady = start-up solution
    assert m["centerline_rel_error"] <= 0.01
    assert m["centerline_rel_error"] <= RATCHET * recorded("poiseuille_centerline_rel_error_40")


def test_hydrostatic_box_stays_at_rest():
    result, _ = run_case("hydrostatic")
    m = result["metrics"]
    print(f"hydrostatic: max|u|/c0 = {m['max_speed_over_c0']:.3e}, escaped {m['particles_escaped']}")
    assert result["status"] == "ok"
    assert result["t_end"] * result["parameters"]["c0"] >= 50 * 1.0   # 50 acoustic crossings of L = 1
    assert m["max_speed_over_c0"] <= 1e-3
    assert m["particles_escaped"] == 0
    assert m["max_speed_over_c0"] <= RATCHET * recorded("hydrostatic_max_speed_over_c0_40")


def test_taylor_green_decay_at_50():
    """Goal 2 % at 50 per side (issue #2); measured 0.78 %, the mode amplitude
    (``mode_amplitude_rel_error``) 0.73 %. The 100-per-side goal (1 %) is a gate
    of ``sphv verify`` (measured 0.42 %)."""
    resolution, goal = 50, 0.02
    result, _ = run_case("taylor_green", f"resolution={resolution}")
    m = result["metrics"]
    print(f"taylor-green {resolution}: decay_rel_error {m['decay_rel_error']:.4%}, l1 {m['l1_velocity_error']:.4%}")
    assert result["status"] == "ok"
    assert m["decay_rel_error"] <= goal
    assert m["mode_amplitude_rel_error"] <= goal      # the decay itself, not only the noisy max|u|
    assert m["decay_rel_error"] <= RATCHET * recorded("taylor_green_decay_rel_error_50")
    assert m["l1_velocity_error"] <= RATCHET * recorded("taylor_green_l1_velocity_error_50")


def test_poiseuille_with_continuity_density():
    """The continuity-density option meets the same 1 % goal (measured 0.52 %)."""
    result, _ = run_case("poiseuille", "numerics.density=continuity")
    assert result["status"] == "ok"
    assert result["metrics"]["centerline_rel_error"] <= 0.01


def test_hydrostatic_box_at_rest_with_continuity_density():
    """Continuity density, with rho advanced in the drift (sph_core.integrator), keeps the
    box at rest through 50 crossings (measured max|u|/c0 9.3e-5; 4.0e-7 with the
    corrected gradients). Kicked with the velocities it reached 0.13."""
    for extra in (["numerics.density=continuity"],
                  ["numerics.density=continuity", "numerics.pressure_gradient=corrected"]):
        result, _ = run_case("hydrostatic", *extra)
        m = result["metrics"]
        assert result["status"] == "ok"
        assert m["max_speed_over_c0"] <= 1e-3
        assert m["particles_escaped"] == 0
