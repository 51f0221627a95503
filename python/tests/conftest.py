import os
import pathlib
import sys

import pytest

HERE = pathlib.Path(__file__).resolve().parent
SOURCE = pathlib.Path(os.environ.get("ANICLIPART_SOURCE_DIR", HERE.parents[1]))
SHARED = pathlib.Path(os.environ.get("ANICLIPART_SHARED_DIR", SOURCE.parent / "shared"))
CLI = os.environ.get("ANICLIPART_CLI", str(SOURCE / "build" / "apps" / "cli" / "aniclipart"))
if os.environ.get("ANICLIPART_PYTHONPATH"):
    sys.path[:0] = os.environ["ANICLIPART_PYTHONPATH"].split(os.pathsep)


@pytest.fixture
def dancer():
    return str(SOURCE / "examples" / "clipart" / "dancer.svg")


@pytest.fixture
def tiny_model():
    return str(SHARED / "fixtures" / "tiny-t2v")


@pytest.fixture
def cli():
    return CLI
