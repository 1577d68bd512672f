"""Stream bubbles for steady flow visualization (Zhang and Pang 2001), over the C++ library.

Cells are (8, 3) float64 arrays of corners in VTK order; surfaces, meshes and points are
(n, 3) float64 arrays with (m, 3) int32 triangles. Errors are ``bubbles.Error`` and its
subclasses ``InvalidInput`` (also a ``ValueError``), ``InvalidCell`` and ``IoError`` (also an
``OSError``), with the library's messages. See docs/python.md.
"""
from ._core import *  # noqa: F401,F403  (the extension module: every binding)
from ._core import __doc__ as _core_doc  # noqa: F401

__version__ = "0.1.0"
