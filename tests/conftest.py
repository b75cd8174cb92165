import pytest

from support import ROBOTS


@pytest.fixture(params=ROBOTS)
def robot(request):
    """Every shipped robot whose spec exists."""
    return request.param
