import pytest

from support import ROBOTS


@pytest.fixture(params=ROBOTS)
def robot(request):
    """Every shipped robot whose spec exists."""
    return request.param


# Tests of more than ~10 s on one core (measured with --junitxml on this machine), left out of `make test-fast`.
SLOW = (
    "test_bench_detection.py::",
    "test_experiments.py::test_paper_cup",
    "test_experiments.py::test_tables_adaptive_unbiased_pdff_biased",
    "test_experiments.py::test_unknown_payload",
    "test_experiments.py::test_parameter_convergence",
    "test_experiments.py::test_antimasking",
    "test_derive_dynamics.py::test_base_regressor_reproduces_full",
    "test_derive_lagrange.py::test_newton_euler_equals_lagrange",
    "test_base_params.py::test_eight_joint_chain",
    "test_sequential.py::test_mahalanobis_uses_the_calibrated_covariance",
    "test_sequential.py::test_designed_detector_false_alarms_on_white_noise",
    "test_cache.py::test_sigkill_during_compile",
    "test_codegen.py::test_compiled_equals_sympy",
    # issue 14 (make test-fast <= 60 s): measured 8-45 s each in `pytest -n 2 -m "not slow" --durations=60` at
    # load 5-6; a cheaper sibling of each stays in the fast subset (arm3 / planar2 robot, one damage kind, one
    # kill point, the [fd] sensor variant); all of them still run in `make test` and CI
    "test_identify_log.py::",                                        # two 24 s closed-loop runs (45 s, 38 s)
    "test_identification.py::test_setup_does_not_see_the_plant[panda]",
    "test_identification.py::test_identification_converges_short[puma560]",
    "test_identification.py::test_identification_converges_short[ur5]",
    "test_identification.py::test_identification_converges_short[panda]",
    "test_cache.py::test_swapped_library_is_rebuilt",
    "test_cache.py::test_damaged_library_is_rebuilt[garbage]",
    "test_cache.py::test_damaged_library_is_rebuilt[empty]",
    "test_cache.py::test_damaged_library_is_rebuilt[no_sidecar]",
    "test_cache.py::test_damaged_library_is_rebuilt[bad_sidecar]",
    "test_codegen.py::test_two_processes_cold_cache",
    "test_sequential.py::test_glr_against_brute_force_and_conservative_design",
    "test_faults.py::test_small_faults_measured_outcomes[true]",
    "test_kill.py::test_sigkill_during_derive[write:1]",
    "test_kill.py::test_sigkill_during_derive[before_swap:1]",
    "test_kill.py::test_sigkill_during_derive[after_swap:1]",
)


def pytest_collection_modifyitems(config, items):
    for item in items:
        if any(s in item.nodeid for s in SLOW):
            item.add_marker(pytest.mark.slow)
