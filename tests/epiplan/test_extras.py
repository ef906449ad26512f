"""epiplan's optional libraries: one clear error naming the extra."""

from __future__ import annotations

import subprocess
import sys

import pytest

from epiplan.errors import EpiplanError, MissingExtraError
from epiplan.extras import require


def test_a_missing_library_names_its_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "shapely", None)
    with pytest.raises(MissingExtraError, match=r"^epiplan.sim needs shapely, which the "
                       r"'planner' extra installs: pip install 'epiplan\[planner\]'$") as caught:
        require("shapely", "planner", "epiplan.sim")
    assert isinstance(caught.value, EpiplanError) and isinstance(caught.value, ImportError)
    assert caught.value.name == "shapely"


def test_the_simulator_without_shapely_names_the_planner_extra():
    code = ("import sys; sys.modules['shapely'] = None\n"
            "try:\n    import epiplan.sim.world\n"
            "except Exception as error:\n    print(type(error).__name__, error)")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True)
    assert result.stdout == ("MissingExtraError epiplan.sim needs shapely, which the 'planner' "
                             "extra installs: pip install 'epiplan[planner]'\n")
