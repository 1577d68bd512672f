# Type stubs of the package bubbles: everything comes from the extension module.
from ._core import *  # noqa: F401,F403
from ._core import (Error as Error, InvalidCell as InvalidCell, InvalidInput as InvalidInput,
                    IoError as IoError)

__version__: str
