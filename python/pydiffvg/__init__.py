"""Top-level `pydiffvg` shim: DiffVG's import name, served by aniclipart.pydiffvg (no DiffVG build needed).
Installed only when asked for (see the README), so that it never shadows a real DiffVG by surprise."""
from aniclipart.pydiffvg import *  # noqa: F401,F403
from aniclipart.pydiffvg import __all__  # noqa: F401
