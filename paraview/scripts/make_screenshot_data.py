"""Writes the grid of screenshot_scene.py (the obstacle-hole test's grid) into argv[1]."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests"))
import test_data as td  # noqa: E402

img = td.image(lambda x, y, z: (1.0, 0.0, 0.0), (-2, -1, -1), (2, 1, 1), (81, 41, 41))
td.write(td.with_spherical_hole(img, (0, 0, 0), 0.2), os.path.join(sys.argv[1], "hole.vtu"))
