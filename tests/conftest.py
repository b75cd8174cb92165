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
)


def pytest_collection_modifyitems(config, items):
    for item in items:
        if any(s in item.nodeid for s in SLOW):
            item.add_marker(pytest.mark.slow)
