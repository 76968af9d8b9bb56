"""facerig's errors: :func:`require` returns an optional backend's module or raises
:class:`MissingBackend` (exit 1), naming the feature, the module and its install hint."""

from __future__ import annotations

import pytest

from facerig.errors import FacerigError, MissingBackend, require


def test_require_returns_the_module_or_names_feature_module_and_hint() -> None:
    assert require("json", "reading JSON").__name__ == "json"
    with pytest.raises(MissingBackend) as caught:
        require("facerig_no_such_backend", "the frobnicator", hint="pip install frob")
    error = caught.value
    assert isinstance(error, FacerigError) and error.exit_code == 1
    assert str(error).startswith("the frobnicator needs facerig_no_such_backend, which is "
                                 "not available (No module named 'facerig_no_such_backend')")
    assert str(error).endswith("install it with `pip install frob`")


@pytest.mark.parametrize("module, hint", [
    ("distributed", "pip install 'facerig[farm]'"),
    ("etcpak", "pip install etcpak"),
    ("OpenGL.EGL", "sudo apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri libgl1 "
                   "libxrender1"),
])
def test_each_backend_has_its_install_hint(module: str, hint: str) -> None:
    assert MissingBackend("feature", module).hint == hint
